//! Every subcommand, and every argument and option of each, has help text:
//! read from `aerostab --help` and `aerostab <sub> --help` as a user sees them.

mod common;

use common::aerostab;

/// The help text `aerostab <args> --help` prints.
fn help(args: &[&str]) -> String {
    let mut all = args.to_vec();
    all.push("--help");
    let out = aerostab(&all);
    assert!(
        out.status.success(),
        "aerostab {} failed: {}",
        all.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("help is UTF-8")
}

/// The entries of one section (`Commands:`, `Arguments:`, `Options:`) of a
/// help text: each entry's name (the text before the description) and its
/// description, empty when there is none. clap puts the description after
/// two or more spaces on the entry's line or, in the long format, on the
/// more deeply indented lines below it.
fn section(text: &str, title: &str) -> Vec<(String, String)> {
    let mut entries: Vec<(String, String)> = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if !line.starts_with(' ') {
            inside = line.trim_end() == title;
            continue;
        }
        if !inside || line.trim().is_empty() {
            continue;
        }
        let indent = line.len() - line.trim_start().len();
        let body = line.trim();
        // Entries start at column 2 (6 for a long option without a short
        // one); descriptions below an entry are indented further.
        if indent <= 6 {
            let (name, description) = match body.find("  ") {
                Some(i) => (&body[..i], body[i..].trim()),
                None => (body, ""),
            };
            entries.push((name.to_owned(), description.to_owned()));
        } else if let Some(last) = entries.last_mut() {
            // A wrapped or next-line description.
            if !last.1.is_empty() {
                last.1.push(' ');
            }
            last.1.push_str(body);
        }
    }
    entries
}

/// Whether a description says something: clap's own `[default: …]`,
/// `[possible values: …]` and `Possible values:` are not help text.
fn describes(description: &str) -> bool {
    let d = description.trim();
    !d.is_empty() && !d.starts_with('[') && !d.starts_with("Possible values:")
}

/// The subcommands listed in this help text, without clap's own `help`.
fn subcommands(text: &str) -> Vec<String> {
    section(text, "Commands:")
        .into_iter()
        .map(|(name, _)| name)
        .filter(|name| name != "help")
        .collect()
}

#[test]
fn every_subcommand_and_every_option_has_help() {
    let top = help(&[]);
    let commands = section(&top, "Commands:");
    assert!(
        commands.len() > 10,
        "expected the subcommands in `aerostab --help`:\n{top}"
    );
    let mut missing = Vec::new();
    for (name, description) in &commands {
        if !describes(description) {
            missing.push(format!("aerostab {name}"));
        }
    }
    // Every subcommand, and theirs in turn (`fit compare`).
    let mut queue: Vec<Vec<String>> = subcommands(&top).into_iter().map(|c| vec![c]).collect();
    let mut checked = 0;
    while let Some(path) = queue.pop() {
        let args: Vec<&str> = path.iter().map(String::as_str).collect();
        let text = help(&args);
        let options = section(&text, "Options:");
        assert!(
            options.iter().any(|(name, _)| name.contains("--help")),
            "no options found in `aerostab {} --help`:\n{text}",
            path.join(" ")
        );
        for (name, description) in section(&text, "Arguments:").iter().chain(&options) {
            checked += 1;
            if !describes(description) {
                missing.push(format!("aerostab {}: {name}", path.join(" ")));
            }
        }
        for (name, description) in section(&text, "Commands:") {
            if name != "help" && !describes(&description) {
                missing.push(format!("aerostab {} {name}", path.join(" ")));
            }
        }
        for sub in subcommands(&text) {
            let mut p = path.clone();
            p.push(sub);
            queue.push(p);
        }
    }
    assert!(checked > 50, "only {checked} arguments found");
    assert!(
        missing.is_empty(),
        "without help text:\n  {}",
        missing.join("\n  ")
    );
}
