//! The parser's unit tests: messages, spans and `--set` handling.

use super::value::as_number;
use super::*;
use crate::error::Problem;

fn err(src: &str) -> GraphError {
    match Graph::parse("t.toml", src, &[]) {
        Ok(_) => panic!("expected an error for:\n{src}"),
        Err(e) => e,
    }
}

/// The problem of `kind`, checking its message names the file and its
/// location is `line`.
fn problem<'e>(e: &'e GraphError, kind: ErrorKind, line: usize, needle: &str) -> &'e Problem {
    let p = e
        .problems
        .iter()
        .find(|p| p.kind == kind)
        .unwrap_or_else(|| panic!("no {kind:?} in:\n{}", e.plain()));
    assert_eq!(p.line, line, "{}", e.plain());
    let text = p.to_string();
    assert!(text.starts_with(&format!("t.toml:{line}:")), "{text}");
    assert!(text.contains(needle), "{text} should mention {needle}");
    // The fancy report renders without panicking and shows the file.
    assert!(e.report(false).contains("t.toml"));
    p
}

const OK: &str = "version = 1\noutput = \"g\"\n[nodes.x]\ntype = \"coordinate\"\n[nodes.g]\ntype = \"grey\"\ninput = \"x\"\n";

#[test]
fn a_valid_file_parses() {
    let g = Graph::parse("t.toml", OK, &[]).unwrap();
    assert_eq!(g.nodes.len(), 2);
    assert_eq!(g.outputs[0].name, "color");
    assert_eq!(g.nodes[1].args[0], Arg::Ref(0));
}

#[test]
fn unknown_type_suggests() {
    let e = err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"gery\"\ninput = 1\n");
    problem(&e, ErrorKind::UnknownType, 4, "gery");
    assert_eq!(e.problems[0].help.as_deref(), Some("did you mean `grey`?"));
}

#[test]
fn misspelt_key_suggests() {
    let e = err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 1\nscael = 2\n");
    problem(&e, ErrorKind::UnknownKey, 6, "scael");
    assert!(e.problems[0].help.as_deref().unwrap().contains("`scale`"));
    let e = err("version = 1\noutptu = \"g\"\n");
    problem(&e, ErrorKind::UnknownKey, 2, "outptu");
}

#[test]
fn wrong_type() {
    let e =
        err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 1\nscale = true\n");
    problem(&e, ErrorKind::WrongType, 6, "scale");
    // A colour node where a scalar is expected.
    let e = err("version = 1\noutput = \"g\"\n[nodes.c]\ntype = \"rgb\"\n[nodes.g]\ntype = \"grey\"\ninput = \"c\"\n");
    problem(&e, ErrorKind::WrongType, 7, "input");
}

#[test]
fn out_of_range() {
    let e =
        err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"select\"\ninput = 1\nedge = -2\n");
    problem(&e, ErrorKind::OutOfRange, 6, "edge");
    let e = err("version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"coordinate\"\naxis = \"w\"\n");
    problem(&e, ErrorKind::OutOfRange, 5, "axis");
}

#[test]
fn missing_reference() {
    let e = err("version = 1\noutput = \"g\"\n[nodes.base]\ntype = \"coordinate\"\n[nodes.g]\ntype = \"grey\"\ninput = \"bsae\"\n");
    problem(&e, ErrorKind::MissingReference, 7, "bsae");
    assert_eq!(e.problems[0].help.as_deref(), Some("did you mean `base`?"));
}

#[test]
fn cycle() {
    let e = err("version = 1\noutput = \"g\"\n[nodes.a]\ntype = \"abs\"\ninput = \"b\"\n[nodes.b]\ntype = \"abs\"\ninput = \"a\"\n[nodes.g]\ntype = \"grey\"\ninput = \"a\"\n");
    let p = e
        .problems
        .iter()
        .find(|p| p.kind == ErrorKind::Cycle)
        .unwrap();
    assert!(p.message.contains("a -> b -> a"), "{}", p.message);
    assert!(p.line == 5 || p.line == 8, "{}", p.line);
}

#[test]
fn a_declared_name_like_an_inline_child_is_a_clash_not_a_cycle() {
    // `a.input` is both a declared node and the name the inline table
    // of `a`'s `input` gets: once reported as "cycle: a.input -> a.input".
    let e = err("version = 1\noutput = \"a\"\n[nodes.\"a.input\"]\ntype = \"fbm\"\n[nodes.a]\ntype = \"grey\"\ninput = { type = \"clamp\", input = \"a.input\", min = 0, max = 1 }\n");
    assert!(!e.has(ErrorKind::Cycle), "{}", e.plain());
    let p = problem(&e, ErrorKind::NameClash, 3, "a.input");
    assert!(p.message.contains("line 7"), "{}", p.message);
    assert_eq!(e.problems.len(), 1, "{}", e.plain());
}

#[test]
fn no_output() {
    let e = err("version = 1\n[nodes.x]\ntype = \"coordinate\"\n");
    problem(&e, ErrorKind::NoOutput, 1, "no output");
}

#[test]
fn missing_param_and_version() {
    let e = err("output = \"g\"\n[nodes.g]\ntype = \"grey\"\n");
    problem(&e, ErrorKind::MissingParam, 2, "input");
    assert!(e.has(ErrorKind::Version));
    let e = err("version = 7\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 0\n");
    problem(&e, ErrorKind::Version, 1, "version");
}

#[test]
fn syntax_error_has_a_location() {
    let e = err("version = 1\n[nodes.g\ntype = 3\n");
    problem(&e, ErrorKind::Syntax, 2, "TOML");
}

#[test]
fn all_problems_in_one_pass() {
    let e = err("version = 1\noutput = \"g\"\n[nodes.a]\ntype = \"nope\"\n[nodes.b]\ntype = \"grey\"\ninput = 1\nsclae = 1\n[nodes.g]\ntype = \"grey\"\ninput = \"zzz\"\noffset = \"x\"\n");
    for k in [
        ErrorKind::UnknownType,
        ErrorKind::UnknownKey,
        ErrorKind::MissingReference,
    ] {
        assert!(e.has(k), "{k:?} missing from\n{}", e.plain());
    }
    assert!(e.problems.len() >= 4, "{}", e.plain());
    // Sorted by position.
    assert!(e.problems.windows(2).all(|w| w[0].line <= w[1].line));
}

#[test]
fn inline_nodes_and_overrides() {
    let src = "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = { type = \"coordinate\", axis = \"y\" }\n";
    let g = Graph::parse("t.toml", src, &[]).unwrap();
    assert_eq!(g.nodes.len(), 2);
    assert_eq!(g.nodes[1].name, "g.input");
    let g = Graph::parse(
        "t.toml",
        src,
        &["g.input.axis=x".into(), "g.scale=2".into()],
    )
    .unwrap();
    assert_eq!(g.nodes[0].args[1], Arg::Num(2.0));
    assert_eq!(g.nodes[1].args[1], Arg::Text("x".into()));
    // Overrides are validated like the file, pointing at the override.
    let e = Graph::parse("t.toml", src, &["g.scael=2".into()]).unwrap_err();
    let p = &e.problems[0];
    assert_eq!(p.kind, ErrorKind::UnknownKey);
    assert!(p.line > 5, "{}", e.plain());
    let e = Graph::parse("t.toml", src, &["g.input.axis=w".into()]).unwrap_err();
    assert_eq!(e.problems[0].kind, ErrorKind::OutOfRange);
    let e = Graph::parse("t.toml", src, &["nope.scale=2".into()]).unwrap_err();
    assert_eq!(e.problems[0].kind, ErrorKind::MissingReference);
    let e = Graph::parse("t.toml", src, &["garbage".into()]).unwrap_err();
    assert_eq!(e.problems[0].kind, ErrorKind::Override);
}

#[test]
fn split_set_keys_and_values() {
    let p = split_set(" g.scale = 2.5 ").unwrap();
    assert_eq!((p.key, p.key_span.clone()), ("g.scale", 1..8));
    assert_eq!(p.value_start, 11);
    assert_eq!(as_number(p.value.get_ref()), Some(2.5));
    // A bare word is a string; TOML arrays and quoted strings parse.
    let p = split_set("n.axis=y").unwrap();
    assert_eq!(p.value.get_ref().as_str(), Some("y"));
    assert_eq!(p.value.span(), 0..1);
    let p = split_set("n.c=[1, 0.5, 0]").unwrap();
    assert_eq!(p.value.get_ref().as_array().map(|a| a.len()), Some(3));
    assert_eq!(
        split_set("k=\"a b\"").unwrap().value.get_ref().as_str(),
        Some("a b")
    );
    // No `=`, an empty key, a value that is neither TOML nor a word.
    for bad in ["n.k", "=3", "n.k=", "n.k=a b", "n.k=[1,"] {
        assert!(split_set(bad).is_none(), "{bad}");
    }
}

#[test]
fn append_overrides_layout() {
    let (c, spans) = append_overrides("a = 1", ["x.y=2", "p\nq"]);
    assert_eq!(c, "a = 1\n# --set overrides\n# --set x.y=2\n# --set p q\n");
    assert_eq!(&c[spans[0].clone()], "x.y=2");
    assert_eq!(&c[spans[1].clone()], "p q");
    let (c, spans) = append_overrides("a = 1\n", std::iter::empty());
    assert_eq!((c.as_str(), spans.len()), ("a = 1\n", 0));
}

/// A prefixed override sets the same value as the plain one; an
/// override of another part is listed (same line numbers) but ignored.
#[test]
fn prefixed_and_listed_overrides() {
    let doc = format!(
        "[scene]\nx = 1\n[texture.t]\n{}",
        OK.replace("[nodes", "[texture.t.nodes")
    );
    let plain = Graph::parse("t.toml", OK, &["x.axis=y".into()]).unwrap();
    let ovr = [
        Override {
            text: "scene.x=2",
            start: None,
        },
        Override {
            text: "texture.t.x.axis=y",
            start: Some(10),
        },
    ];
    let g = Graph::parse_with("s.toml", &doc, &["texture", "t"], &ovr).unwrap();
    assert_eq!(g.nodes[0].args, plain.nodes[0].args);
    assert_eq!(g.nodes[0].args[1], Arg::Text("y".into()));
    // A bad value points at the prefixed text: the last line, column
    // of the value (after `# --set texture.t.x.axis=`).
    let ovr = [
        Override {
            text: "scene.x=2",
            start: None,
        },
        Override {
            text: "texture.t.x.axis=w",
            start: Some(10),
        },
    ];
    let e = Graph::parse_with("s.toml", &doc, &["texture", "t"], &ovr).unwrap_err();
    let p = &e.problems[0];
    assert_eq!(p.kind, ErrorKind::OutOfRange, "{}", e.plain());
    assert_eq!(p.line, doc.lines().count() + 3, "{}", e.plain());
    assert_eq!(
        p.column,
        "# --set texture.t.x.axis=".len() + 1,
        "{}",
        e.plain()
    );
    // A start inside a character or past the end: the whole text.
    let ovr = [Override {
        text: "x.axis=y",
        start: Some(99),
    }];
    assert!(Graph::parse_with("t.toml", OK, &[], &ovr).is_ok());
}
