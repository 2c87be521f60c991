//! Issue 24's acceptance: every function in the crates is at most 80 lines long, but for the
//! few exceptions listed with their reason. A small scanner finds the functions: it blanks
//! comments, strings, raw strings and char literals, then matches each `fn`'s braces.

use std::path::{Path, PathBuf};

/// The longest a function may be, in lines from its `fn` line to its closing brace's.
const MAX_LINES: usize = 80;

/// The crates scanned, from the workspace root.
const CRATES: [&str; 5] = ["core", "cli", "fmu", "ros", "zenoh-node"];

/// The functions allowed over [`MAX_LINES`]: (file, function, why). None today; an entry
/// must say why its function cannot be split.
const EXCEPTIONS: &[(&str, &str, &str)] = &[];

/// A function with a body.
#[derive(Debug, PartialEq)]
struct Function {
    name: String,
    /// Its `fn` line, from 1.
    line: usize,
    /// Lines from the `fn` line to the closing brace's, both included.
    lines: usize,
}

#[test]
fn every_function_is_at_most_80_lines_but_the_listed_exceptions() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut long = Vec::new();
    let mut still_long = Vec::new();
    for file in CRATES.iter().flat_map(|c| rust_files(&root.join(c))) {
        let name = file
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let source = std::fs::read_to_string(&file).unwrap();
        for f in functions(&source).into_iter().filter(|f| f.lines > MAX_LINES) {
            if EXCEPTIONS
                .iter()
                .any(|&(file, fun, _)| file == name && fun == f.name)
            {
                still_long.push((name.clone(), f.name.clone()));
            } else {
                long.push(format!("{name}:{} {} ({} lines)", f.line, f.name, f.lines));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_LINES} lines; split them:\n{}",
        long.join("\n")
    );
    let stale: Vec<_> = EXCEPTIONS
        .iter()
        .filter(|&&(file, fun, _)| !still_long.contains(&(file.to_string(), fun.to_string())))
        .collect();
    assert!(
        stale.is_empty(),
        "exceptions no longer over {MAX_LINES} lines; remove them from EXCEPTIONS: {stale:?}"
    );
}

/// Every `.rs` file under `dir`, build output (`target/`) left out.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "target") {
                files.extend(rust_files(&path));
            }
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
    files.sort();
    files
}

/// Every function with a body in `source`, nested ones too, in the order they start.
fn functions(source: &str) -> Vec<Function> {
    let code: Vec<char> = code_only(source).chars().collect();
    let mut line_of = Vec::with_capacity(code.len());
    let mut line = 1;
    for &c in &code {
        line_of.push(line);
        line += usize::from(c == '\n');
    }
    let mut found = Vec::new();
    for i in 0..code.len() {
        let Some((name, after)) = fn_name(&code, i) else {
            continue;
        };
        if let Some(open) = body_start(&code, after) {
            let close = matching_brace(&code, open);
            found.push(Function {
                name,
                line: line_of[i],
                lines: line_of[close] - line_of[i] + 1,
            });
        }
    }
    found
}

fn is_ident(c: Option<&char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || *c == '_')
}

/// The name after the keyword `fn` at `i` and the index after it (not `fn(..)`, a type).
fn fn_name(code: &[char], i: usize) -> Option<(String, usize)> {
    let starts_word = i == 0 || !is_ident(code.get(i - 1));
    if !starts_word || code.get(i..i + 2)? != ['f', 'n'] || !code.get(i + 2)?.is_whitespace() {
        return None;
    }
    let start = (i + 2..code.len()).find(|&k| !code[k].is_whitespace())?;
    let end = (start..code.len())
        .find(|&k| !is_ident(code.get(k)))
        .unwrap_or(code.len());
    (end > start).then(|| (code[start..end].iter().collect(), end))
}

/// The body's `{` after a signature from `from`; `None` for a declaration ending in `;`.
fn body_start(code: &[char], from: usize) -> Option<usize> {
    let mut depth = 0i32;
    for (k, &c) in code.iter().enumerate().skip(from) {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ';' if depth == 0 => return None,
            '{' if depth == 0 => return Some(k),
            _ => {}
        }
    }
    None
}

/// The `}` that closes the `{` at `open` (the file's end if none does).
fn matching_brace(code: &[char], open: usize) -> usize {
    let mut depth = 0;
    for (k, &c) in code.iter().enumerate().skip(open) {
        depth += i32::from(c == '{') - i32::from(c == '}');
        if depth == 0 {
            return k;
        }
    }
    code.len() - 1
}

/// `source` with every comment, string and char literal blanked (newlines kept), so that no
/// brace or `fn` inside one is seen.
fn code_only(source: &str) -> String {
    let chars: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let mut i = 0;
    while i < chars.len() {
        match literal_end(&chars, i) {
            Some(end) => {
                out.extend(chars[i..end].iter().map(|&c| if c == '\n' { '\n' } else { ' ' }));
                i = end;
            }
            None => {
                out.push(chars[i]);
                i += 1;
            }
        }
    }
    out
}

/// Where the comment or literal starting at `i` ends, if one starts there.
fn literal_end(c: &[char], i: usize) -> Option<usize> {
    let next = c.get(i + 1).copied();
    match c[i] {
        '/' if next == Some('/') => Some((i..c.len()).find(|&k| c[k] == '\n').unwrap_or(c.len())),
        '/' if next == Some('*') => Some(block_comment_end(c, i)),
        '"' => Some(string_end(c, i + 1)),
        'r' | 'b' if i == 0 || !is_ident(c.get(i - 1)) => prefixed_string_end(c, i),
        '\'' => char_end(c, i),
        _ => None,
    }
}

/// The end of the (nested) block comment at `i`.
fn block_comment_end(c: &[char], i: usize) -> usize {
    let (mut depth, mut k) = (0, i);
    while k + 1 < c.len() {
        match (c[k], c[k + 1]) {
            ('/', '*') => (depth, k) = (depth + 1, k + 2),
            ('*', '/') => {
                (depth, k) = (depth - 1, k + 2);
                if depth == 0 {
                    return k;
                }
            }
            _ => k += 1,
        }
    }
    c.len()
}

/// The end of a string whose text starts at `from` (after its `"`).
fn string_end(c: &[char], from: usize) -> usize {
    let mut k = from;
    while k < c.len() {
        match c[k] {
            '\\' => k += 2,
            '"' => return k + 1,
            _ => k += 1,
        }
    }
    c.len()
}

/// The end of `b"…"`, `r"…"`, `r#"…"#` or `br#"…"#` at `i`; `None` for an identifier.
fn prefixed_string_end(c: &[char], i: usize) -> Option<usize> {
    let mut k = i + usize::from(c[i] == 'b');
    if c.get(k) != Some(&'r') {
        return (c[i] == 'b' && c.get(k) == Some(&'"')).then(|| string_end(c, k + 1));
    }
    k += 1;
    let hashes = c[k..].iter().take_while(|&&h| h == '#').count();
    k += hashes;
    if c.get(k) != Some(&'"') {
        return None;
    }
    let closing: Vec<char> = std::iter::once('"')
        .chain(std::iter::repeat_n('#', hashes))
        .collect();
    (k + 1..c.len())
        .find(|&e| c[e..].starts_with(&closing))
        .map(|e| e + closing.len())
        .or(Some(c.len()))
}

/// The end of the char literal at `i` (`'{'`, `'\''`, `'\u{7b}'`); `None` for a lifetime.
fn char_end(c: &[char], i: usize) -> Option<usize> {
    if c.get(i + 1) == Some(&'\\') {
        let close = (i + 3..c.len()).find(|&k| c[k] == '\'')?;
        return Some(close + 1);
    }
    (c.get(i + 2) == Some(&'\'')).then_some(i + 3)
}

/// A function of `lines` lines (its `fn` and `}` lines included) whose body holds braces in
/// strings, raw strings, chars and comments, and a lifetime.
fn fixture(name: &str, lines: usize) -> String {
    let tricky = [
        "    let _ = \"}\"; // }",
        "    let _ = r#\"}\"# ; let _ = br\"}\";",
        "    let _ = '}'; let _ = '\\''; let _: &'a str = \"\\\"}\";",
        "    /* } /* { */ } */ let _ = b'{';",
        "    let _ = '\\u{7d}'; let f: fn(u8) -> u8 = |x| x;",
    ];
    let mut text = format!("fn {name}<'a>(x: &'a [u8; 2]) -> usize {{\n");
    for k in 0..lines - 2 {
        text.push_str(tricky[k % tricky.len()]);
        text.push('\n');
    }
    text.push_str("}\n");
    text
}

#[test]
fn the_scanner_measures_functions_through_strings_comments_and_chars() {
    let source = format!(
        "trait T {{\n    fn declared(&self) -> [u8; 2];\n}}\n{}{}",
        fixture("long", 81),
        fixture("short", 80)
    );
    let found = functions(&source);
    assert_eq!(
        found,
        [
            Function {
                name: "long".into(),
                line: 4,
                lines: 81
            },
            Function {
                name: "short".into(),
                line: 85,
                lines: 80
            },
        ]
    );
    let over: Vec<&str> = found
        .iter()
        .filter(|f| f.lines > MAX_LINES)
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(over, ["long"]);
    // A string spanning lines hides its braces and keeps the line count.
    let multi = "fn a() {\n    let _ = \"{\n{\n\";\n}\nfn b() {}\n";
    assert_eq!(
        functions(multi)
            .iter()
            .map(|f| (f.name.as_str(), f.line, f.lines))
            .collect::<Vec<_>>(),
        [("a", 1, 5), ("b", 6, 1)]
    );
}
