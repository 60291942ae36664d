//! The repository explains itself: comments and docs cite docs/design.md by a section that
//! exists, and nothing cites a design file outside the repository.

use std::path::{Path, PathBuf};

/// Folders and files whose text is checked, relative to the crate root.
const CHECKED: [&str; 14] = [
    "src",
    "cli",
    "python",
    "tests",
    "benches",
    "examples",
    "ffi-tests",
    "examples-c",
    "include",
    "cmake",
    "scripts",
    "fuzz/src",
    "fuzz/fuzz_targets",
    "README.md",
];

/// Extensions of the text files looked at.
const TEXT: [&str; 13] = [
    "rs", "c", "cpp", "h", "hpp", "md", "sh", "py", "pyi", "txt", "cmake", "in", "toml",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn text_files(path: &Path, found: &mut Vec<PathBuf>) {
    if path.is_dir() {
        let mut entries: Vec<_> = std::fs::read_dir(path)
            .unwrap_or_else(|error| panic!("{}: {error}", path.display()))
            .map(|entry| entry.expect("a directory entry").path())
            .collect();
        entries.sort();
        for entry in entries {
            // Test inputs (meshes, URDFs, fuzz corpora) are data, not docs.
            if entry.file_name().is_some_and(|name| name == "data") {
                continue;
            }
            text_files(&entry, found);
        }
    } else if path
        .extension()
        .and_then(|extension| extension.to_str())
        .is_some_and(|extension| TEXT.contains(&extension))
    {
        found.push(path.to_owned());
    }
}

/// The text with comment markers at line starts removed and lines joined, so that a citation
/// broken over two comment lines reads as one.
fn joined(text: &str) -> String {
    text.lines()
        .map(|line| {
            let line = line.trim_start();
            ["//!", "///", "//", "*", "#"]
                .iter()
                .find_map(|marker| line.strip_prefix(marker))
                .unwrap_or(line)
                .trim()
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The section names cited as `docs/design.md, "Name"` or `docs/design.md ("Name")`.
fn cited_sections(text: &str) -> Vec<String> {
    let mut sections = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("docs/design.md") {
        rest = &rest[at + "docs/design.md".len()..];
        let after = rest.trim_start_matches([',', ' ', '(']);
        if let Some(quoted) = after.strip_prefix('"')
            && let Some(end) = quoted.find('"')
        {
            sections.push(quoted[..end].to_owned());
        }
    }
    sections
}

#[test]
fn every_design_citation_names_a_section_and_none_points_outside_the_repository() {
    let design = std::fs::read_to_string(root().join("docs/design.md")).expect("docs/design.md");
    let headings: Vec<&str> = design
        .lines()
        .filter_map(|line| line.strip_prefix("## "))
        .collect();
    assert!(
        headings.len() >= 10,
        "docs/design.md has too few sections: {headings:?}"
    );

    let mut files = Vec::new();
    for entry in CHECKED {
        text_files(&root().join(entry), &mut files);
    }
    assert!(files.len() > 100, "only {} files found", files.len());
    let this_file = Path::new(file!()).file_name().expect("a file name");
    let outside = ["DESIGN.md", "DESIGN §", "CRATES.md", "FFI.md"];
    let mut faults = Vec::new();
    let mut citations = 0;
    for file in &files {
        // This file names what it looks for.
        if file.file_name() == Some(this_file) {
            continue;
        }
        let text =
            std::fs::read_to_string(file).unwrap_or_else(|error| panic!("{}: {error}", file.display()));
        let shown = file.strip_prefix(root()).unwrap_or(file).display();
        for name in outside {
            if text.contains(name) {
                faults.push(format!("{shown} cites {name}, which is not in the repository"));
            }
        }
        // The shared test data beside the repository is the one outside path tests use.
        if text
            .match_indices("../shared/")
            .any(|(at, _)| !text[at..].starts_with("../shared/data"))
        {
            faults.push(format!("{shown} points into ../shared/ beyond its test data"));
        }
        for section in cited_sections(&joined(&text)) {
            citations += 1;
            if !headings
                .iter()
                .any(|heading| heading.starts_with(section.as_str()))
            {
                faults.push(format!(
                    "{shown} cites docs/design.md, \"{section}\": no such section"
                ));
            }
        }
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
    assert!(
        citations >= 20,
        "only {citations} citations of docs/design.md sections found"
    );
}

#[test]
fn a_citation_broken_over_comment_lines_is_read_whole() {
    let text = "//! the chart of docs/design.md, \"Units, frames\n//! and poses\".\n";
    assert_eq!(cited_sections(&joined(text)), ["Units, frames and poses"]);
    assert_eq!(
        cited_sections("see docs/design.md (\"Samplers\") and docs/design.md alone"),
        ["Samplers"]
    );
}
