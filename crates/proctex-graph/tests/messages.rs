//! Diagnostics under hostile input: their size and count stay bounded, and
//! each message says what is actually wrong.

use proctex_graph::error::{ErrorKind, MAX_PROBLEMS};
use proctex_graph::Graph;

fn err(src: &str) -> proctex_graph::GraphError {
    match Graph::parse("t.toml", src, &[]) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn sixty_thousand_unknown_keys_report_fifty_and_a_count() {
    let mut src = String::from("version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\n");
    for i in 0..60_000 {
        src.push_str(&format!("k{i} = 1\n"));
    }
    let e = err(&src);
    assert_eq!(e.problems.len(), MAX_PROBLEMS);
    assert_eq!(e.problems.len() + e.omitted, 60_000);
    assert!(e.problems.iter().all(|p| p.kind == ErrorKind::UnknownKey));
    let report = e.report(false);
    assert!(report.contains("and 59950 more problem(s)"), "{report}");
    // 50 short snippets, not 12 MB.
    assert!(report.len() < 64 * 1024, "{} bytes", report.len());
    assert!(e.to_string().contains("60000 problem(s)"), "{e}");
}

/// 60,000 missing references and 60,000 unknown node types: 50 reported,
/// the rest counted, and no did-you-mean search past the 50th (each search
/// scans every node name: 60,000^2 comparisons took minutes); the reported
/// ones still suggest (`n7q` -> `n7`).
#[test]
fn sixty_thousand_missing_references_and_unknown_types_are_counted() {
    let head = "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = 0.5\n";
    let mut refs = String::from(head);
    let mut types = String::from(head);
    for i in 0..60_000 {
        refs.push_str(&format!(
            "[nodes.n{i}]\ntype = \"abs\"\ninput = \"n{i}q\"\n"
        ));
        types.push_str(&format!("[nodes.n{i}]\ntype = \"fbmx{i}\"\n"));
    }
    for (src, kind) in [
        (refs, ErrorKind::MissingReference),
        (types, ErrorKind::UnknownType),
    ] {
        let e = err(&src);
        assert_eq!(e.problems.len(), MAX_PROBLEMS);
        assert_eq!(e.problems.len() + e.omitted, 60_000, "{kind:?}");
        assert!(e.problems.iter().all(|p| p.kind == kind), "{kind:?}");
        // The reported ones still get their suggestion.
        assert!(
            e.problems.iter().all(|p| p.help.is_some()),
            "{kind:?}: {:?}",
            e.problems[0]
        );
    }
}

#[test]
fn a_very_long_unknown_name_gets_no_suggestion_search() {
    let name = "q".repeat(200_000);
    let src = format!("version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\n{name} = 1\n");
    let e = err(&src);
    assert_eq!(e.problems.len(), 1);
    assert!(e.problems[0]
        .help
        .as_deref()
        .unwrap_or("")
        .contains("takes"));
    // The 200 kB line is cut in the report.
    let report = e.report(false);
    assert!(report.len() < 4096, "{} bytes", report.len());
}

#[test]
fn deep_inline_nesting_is_refused_without_echoing_the_line() {
    let depth = 100_000;
    let value = format!(
        "{}\"x\"{}",
        "{ type = \"neg\", input = ".repeat(depth),
        " }".repeat(depth)
    );
    let src = format!(
        "version = 1\noutput = \"g\"\n[nodes.x]\ntype = \"coordinate\"\n[nodes.g]\ntype = \"neg\"\ninput = {value}\n"
    );
    let e = err(&src);
    let report = e.report(false);
    assert!(report.len() < 16 * 1024, "{} bytes", report.len());
    assert!(report.contains("t.toml:7:"), "{report}");
}

#[test]
fn an_integer_too_large_for_i64_is_out_of_range_not_a_wrong_type() {
    let src =
        "version = 1\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\nseed = 99999999999999999999\n";
    let e = err(src);
    let p = &e.problems[0];
    assert_eq!(p.kind, ErrorKind::OutOfRange, "{}", e.plain());
    assert!(p.message.contains("99999999999999999999"), "{}", p.message);
    assert!(!p.message.contains("found an integer"), "{}", p.message);
    assert!(p.help.as_deref().unwrap().contains("4294967295"), "{p:?}");
}

#[test]
fn an_unsupported_version_is_shown_as_written() {
    for (v, shown) in [
        ("2", "version 2"),
        ("2.5", "version 2.5"),
        ("\"one\"", "version \"one\""),
    ] {
        let e = err(&format!(
            "version = {v}\noutput = \"n\"\n[nodes.n]\ntype = \"perlin\"\n"
        ));
        let p = e
            .problems
            .iter()
            .find(|p| p.kind == ErrorKind::Version)
            .unwrap();
        assert!(
            p.message.contains(shown) && !p.message.contains("Some("),
            "{}",
            p.message
        );
    }
}

#[test]
fn clamp_with_min_above_max_is_refused_at_min() {
    let src = "version = 1\noutput = \"c\"\n[nodes.c]\ntype = \"clamp\"\ninput = { type = \"constant\", value = 0.5 }\nmin = 2\nmax = 1\n";
    let g = Graph::parse("t.toml", src, &[]).unwrap();
    let e = proctex_graph::Program::compile(&g, None, proctex_graph::Options::default())
        .err()
        .expect("min > max is an error");
    let text = e.plain();
    assert!(
        text.contains("`min` = 2 is greater than `max` = 1"),
        "{text}"
    );
    assert!(text.contains("t.toml:6:"), "{text}");
    // Ordered (or equal) bounds compile.
    let ok = src.replace("min = 2", "min = 1");
    let g = Graph::parse("t.toml", &ok, &[]).unwrap();
    assert!(proctex_graph::Program::compile(&g, None, proctex_graph::Options::default()).is_ok());
}
