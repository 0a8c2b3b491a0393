//! `--set KEY=VALUE` overrides: scene keys are written into the parsed
//! document before it is deserialised; `texture.NAME.` overrides are
//! handed to the texture description they name.

use super::ctx::{Ctx, Res};
use std::ops::Range;
use toml::Spanned;

/// A `--set texture.NAME.NODE.KEY=VALUE` override.
pub(super) struct TexSet {
    /// Index into [`Ctx::sets`].
    pub(super) index: usize,
    /// The description it changes: an embedded name or a file reference.
    pub(super) name: String,
    /// Where `NODE.KEY=VALUE` starts in the text.
    pub(super) start: usize,
    /// The text's span in [`Ctx::src`].
    pub(super) span: Range<usize>,
    /// Whether a description of that name took it.
    pub(super) used: std::cell::Cell<bool>,
}

/// What one `--set` changes.
pub(super) enum SetTarget<'a> {
    /// A texture description's parameter (`texture.NAME.NODE.KEY=VALUE`).
    Texture {
        /// The description's name or file reference.
        name: String,
        /// Where `NODE.KEY=VALUE` starts in the text.
        start: usize,
    },
    /// A scene key: its path segments (each with its span in the source)
    /// and the value (spans relative to the override text).
    Scene {
        path: Vec<(String, Range<usize>)>,
        value: Spanned<toml::de::DeValue<'a>>,
    },
}

/// The segments of the dotted TOML key `key` (quoted segments allowed),
/// each with its span in `key`.
pub(super) fn key_segments(key: &str) -> Option<Vec<(String, Range<usize>)>> {
    use toml::de::{DeTable, DeValue};
    let doc = format!("{key} = 0");
    let t = DeTable::parse(&doc).ok()?;
    let mut out = Vec::new();
    let mut cur: &DeTable<'_> = t.get_ref();
    loop {
        let mut it = cur.iter();
        let (k, v) = it.next()?;
        if it.next().is_some() {
            return None;
        }
        out.push((k.get_ref().to_string(), k.span()));
        match v.get_ref() {
            DeValue::Table(t) if out.len() < 64 => cur = t,
            DeValue::Integer(_) => return Some(out),
            _ => return None,
        }
    }
}

/// `v` with every span moved by `off` bytes.
pub(super) fn shifted(
    v: Spanned<toml::de::DeValue<'_>>,
    off: usize,
) -> Spanned<toml::de::DeValue<'_>> {
    use toml::de::DeValue;
    let span = v.span();
    let inner = match v.into_inner() {
        DeValue::Array(a) => DeValue::Array(a.into_iter().map(|e| shifted(e, off)).collect()),
        DeValue::Table(t) => DeValue::Table(
            t.into_iter()
                .map(|(k, v)| {
                    let ks = k.span();
                    (
                        Spanned::new(ks.start + off..ks.end + off, k.into_inner()),
                        shifted(v, off),
                    )
                })
                .collect(),
        ),
        other => other,
    };
    Spanned::new(span.start + off..span.end + off, inner)
}

pub(super) const SET_HELP: &str =
    "--set texture.NAME.NODE.KEY=VALUE changes a texture description of the \
scene; any other KEY=VALUE a scene key (camera.fov=30, object.NAME.material.ks=0.5)";

impl<'a> Ctx<'a> {
    /// Reads the `--set` text at `span`: a texture override or a scene key.
    pub(super) fn classify_set(&self, span: Range<usize>) -> Res<SetTarget<'a>> {
        let text: &'a str = &self.src[span.clone()];
        let malformed = || {
            self.err(
                span.clone(),
                format!("--set expects KEY=VALUE, got `{text}`"),
                Some(SET_HELP.into()),
            )
        };
        let lhs = text.split_once('=').map_or(text, |(l, _)| l);
        let segs = key_segments(lhs).ok_or_else(malformed)?;
        if segs[0].0 == "texture" {
            let Some((name, nspan)) = segs.get(1) else {
                return Err(malformed());
            };
            // `NODE.KEY=VALUE` starts after the dot that follows the name,
            // and after `nodes.` when the full TOML path is written.
            let mut start = lhs[nspan.end..]
                .find('.')
                .map(|i| nspan.end + i + 1)
                .filter(|_| segs.len() >= 3)
                .ok_or_else(|| {
                    self.err(
                        span.clone(),
                        format!("--set `{}` must be texture.NAME.NODE.KEY=VALUE", lhs.trim()),
                        Some("e.g. --set texture.rings.wood.frequency=8".into()),
                    )
                })?;
            if segs.len() >= 5 && segs[2].0 == "nodes" {
                if let Some(i) = lhs[segs[2].1.end..].find('.') {
                    start = segs[2].1.end + i + 1;
                }
            }
            return Ok(SetTarget::Texture {
                name: name.clone(),
                start,
            });
        }
        let parts = proctex_graph::parse::split_set(text).ok_or_else(malformed)?;
        let value = shifted(parts.value, parts.value_start);
        let path = segs
            .into_iter()
            .map(|(s, r)| (s, span.start + r.start..span.start + r.end))
            .collect();
        Ok(SetTarget::Scene { path, value })
    }

    /// Sets the scene key `path` (below `table`) to `value`, creating
    /// missing tables; `whole` is the override's text.
    pub(super) fn set_key(
        &self,
        table: &mut toml::de::DeTable<'a>,
        path: &[(String, Range<usize>)],
        value: Spanned<toml::de::DeValue<'a>>,
        whole: Range<usize>,
    ) -> Res<()> {
        use toml::de::{DeTable, DeValue};
        let key = |i: usize| -> String {
            path[..=i]
                .iter()
                .map(|(s, _)| s.as_str())
                .collect::<Vec<_>>()
                .join(".")
        };
        let Some(((first, first_span), _)) = path.split_first() else {
            return Ok(());
        };
        if path.len() == 1 {
            table.insert(
                Spanned::new(first_span.clone(), first.clone().into()),
                value,
            );
            return Ok(());
        }
        if !table.contains_key(first.as_str()) {
            table.insert(
                Spanned::new(first_span.clone(), first.clone().into()),
                Spanned::new(whole.clone(), DeValue::Table(DeTable::new())),
            );
        }
        let mut cur = table
            .get_mut(first.as_str())
            .map(Spanned::get_mut)
            .ok_or_else(|| self.err(first_span.clone(), "cannot set this key", None))?;
        for (i, (seg, seg_span)) in path.iter().enumerate().skip(1) {
            let last = i + 1 == path.len();
            let here = key(i - 1);
            cur = match cur {
                DeValue::Table(t) => {
                    if last {
                        t.insert(Spanned::new(seg_span.clone(), seg.clone().into()), value);
                        return Ok(());
                    }
                    if !t.contains_key(seg.as_str()) {
                        t.insert(
                            Spanned::new(seg_span.clone(), seg.clone().into()),
                            Spanned::new(whole.clone(), DeValue::Table(DeTable::new())),
                        );
                    }
                    match t.get_mut(seg.as_str()) {
                        Some(v) => v.get_mut(),
                        None => {
                            return Err(self.err(seg_span.clone(), "cannot set this key", None))
                        }
                    }
                }
                DeValue::Array(a) => {
                    // An entry of [[object]] / [[light]]: by index or name.
                    let name_of = |e: &Spanned<DeValue<'_>>| {
                        e.get_ref()
                            .as_table()
                            .and_then(|t| t.get("name"))
                            .and_then(|n| n.get_ref().as_str().map(str::to_owned))
                    };
                    let found = seg
                        .parse::<usize>()
                        .ok()
                        .filter(|&k| k < a.len())
                        .or_else(|| a.iter().position(|e| name_of(e).as_deref() == Some(seg)));
                    let Some(k) = found else {
                        let names: Vec<String> = a.iter().filter_map(name_of).collect();
                        let allowed = if a.is_empty() {
                            "it has no entries".to_owned()
                        } else if names.is_empty() {
                            format!("entries: 0..={}", a.len() - 1)
                        } else {
                            format!(
                                "entries: 0..={}, or by name: {}",
                                a.len() - 1,
                                names.join(", ")
                            )
                        };
                        return Err(self.err(
                            seg_span.clone(),
                            format!(
                                "--set `{}`: `{here}` has no entry `{seg}` ({allowed})",
                                key(path.len() - 1)
                            ),
                            Some("pick an entry by its 0-based index or its `name`".into()),
                        ));
                    };
                    let items: &mut [Spanned<DeValue<'a>>] = a.as_mut();
                    if last {
                        items[k] = value;
                        return Ok(());
                    }
                    items[k].get_mut()
                }
                other => {
                    return Err(self.err(
                        seg_span.clone(),
                        format!(
                            "--set `{}`: `{here}` is a value ({}), not a table",
                            key(path.len() - 1),
                            other.type_str()
                        ),
                        None,
                    ))
                }
            };
        }
        Ok(())
    }

    /// Every `--set` as [`proctex_graph::Graph::parse_with`] takes it for
    /// description `name`: its own applied, the others only listed.
    pub(super) fn graph_overrides(&self, name: &str) -> Vec<proctex_graph::Override<'a>> {
        self.sets
            .iter()
            .enumerate()
            .map(|(i, text)| {
                let mine = self
                    .tex_sets
                    .iter()
                    .find(|t| t.index == i && t.name == name);
                if let Some(t) = mine {
                    t.used.set(true);
                }
                proctex_graph::Override {
                    text,
                    start: mine.map(|t| t.start),
                }
            })
            .collect()
    }

    /// An error for the first `--set texture.NAME.` naming no description.
    pub(super) fn check_tex_sets_used(&self) -> Res<()> {
        let Some(t) = self.tex_sets.iter().find(|t| !t.used.get()) else {
            return Ok(());
        };
        let mut names: Vec<String> = self.graphs.keys().cloned().collect();
        names.sort();
        let mut files = self.files.borrow().clone();
        files.sort();
        files.dedup();
        let all: Vec<&str> = names.iter().chain(&files).map(String::as_str).collect();
        // A file is also suggested by its stem (`marble` for "marble.toml").
        let stems: Vec<&str> = files
            .iter()
            .map(|f| f.rsplit(['/', '\\']).next().unwrap_or(f))
            .map(|f| f.strip_suffix(".toml").unwrap_or(f))
            .collect();
        let sugg = proctex_presets::closest(&t.name, &all)
            .map(|s| {
                if files.iter().any(|f| f == s) {
                    format!("\"{s}\"")
                } else {
                    s.to_owned()
                }
            })
            .or_else(|| {
                let stem = proctex_presets::closest(&t.name, &stems)?;
                let i = stems.iter().position(|s| *s == stem)?;
                Some(format!("\"{}\"", files[i]))
            })
            .map(|s| format!(" (did you mean `texture.{s}`?)"))
            .unwrap_or_default();
        let list = names
            .iter()
            .cloned()
            .chain(files.iter().map(|f| format!("\"{f}\"")))
            .collect::<Vec<_>>();
        Err(self.err(
            t.span.clone(),
            format!(
                "--set: the scene has no texture description `{}`{sugg}",
                t.name
            ),
            Some(if list.is_empty() {
                "the scene embeds no [texture.NAME] table and refers to no description file \
                 (*.toml); presets used by name cannot be changed with --set (write one out \
                 with `proctex show NAME > NAME.toml` and refer to the file)"
                    .into()
            } else {
                format!(
                    "descriptions of this scene: {} (presets used by name cannot be changed with \
                     --set; write one out with `proctex show NAME > NAME.toml`)",
                    list.join(", ")
                )
            }),
        ))
    }
}
