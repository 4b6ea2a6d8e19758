"""The exceptions of aerostab."""


class AerostabError(Exception):
    """Base of every error aerostab raises."""


class ConfigError(AerostabError, ValueError):
    """Input aerostab refuses: a configuration, key, value or option that is
    wrong (the CLI's exit code 2). The message names the file, line, column
    or override and the key, says what is wrong and what is allowed."""


class RunError(AerostabError, RuntimeError):
    """A run or study that failed on valid input: the integration, a file
    that cannot be written (the CLI's exit code 1)."""


# Shown as aerostab.ConfigError, where users catch them.
for _cls in (AerostabError, ConfigError, RunError):
    _cls.__module__ = "aerostab"
del _cls
