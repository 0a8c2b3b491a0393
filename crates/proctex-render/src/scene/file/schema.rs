//! The file's structure as serde reads it (every table denies unknown
//! keys), and toml's messages with did-you-mean suggestions.

use serde::Deserialize;
use toml::Spanned;

/// Adds "did you mean" to toml's "unknown field `x`, expected one of `a`,
/// `b`" and "unknown variant" messages.
pub(super) fn with_suggestion(message: &str) -> String {
    let mut msg = message.trim_end().to_owned();
    // serde names the private raw structs (`expected struct RawCamera`).
    while let Some(i) = msg.find("struct Raw") {
        let end = msg[i + 7..]
            .find(|c: char| !c.is_alphanumeric())
            .map_or(msg.len(), |j| i + 7 + j);
        msg.replace_range(i..end, "a table");
    }
    let Some(rest) = msg
        .strip_prefix("unknown field `")
        .or_else(|| msg.strip_prefix("unknown variant `"))
    else {
        return msg;
    };
    let Some((bad, tail)) = rest.split_once('`') else {
        return msg;
    };
    let cands: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
    match proctex_presets::closest(bad, &cands) {
        Some(s) => format!("{msg} (did you mean `{s}`?)"),
        None => msg,
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScene {
    pub(super) camera: Spanned<RawCamera>,
    #[serde(default)]
    pub(super) render: RawRender,
    #[serde(default)]
    pub(super) light: Vec<Spanned<RawLight>>,
    #[serde(default)]
    pub(super) object: Vec<Spanned<RawObject>>,
    pub(super) fog: Option<Spanned<RawFog>>,
    /// Texture descriptions in the proctex-graph format, checked by
    /// `proctex_graph::Graph::parse_table`.
    #[serde(default)]
    pub(super) texture: toml::Table,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCamera {
    pub(super) position: Spanned<[f64; 3]>,
    pub(super) look_at: Spanned<[f64; 3]>,
    pub(super) up: Option<Spanned<[f64; 3]>>,
    pub(super) fov: Spanned<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRender {
    pub(super) size: Option<Spanned<[u32; 2]>>,
    pub(super) spp: Option<Spanned<u32>>,
    pub(super) seed: Option<u64>,
    pub(super) ambient: Option<Spanned<toml::Value>>,
    pub(super) background: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLight {
    #[serde(rename = "type")]
    pub(super) kind: Spanned<String>,
    pub(super) position: Option<Spanned<[f64; 3]>>,
    pub(super) direction: Option<Spanned<[f64; 3]>>,
    pub(super) intensity: Spanned<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub(super) name: Option<String>,
    pub(super) shape: Spanned<RawShape>,
    pub(super) transform: Option<Spanned<RawTransform>>,
    pub(super) material: Option<Spanned<RawMaterial>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawShape {
    #[serde(rename = "type")]
    pub(super) kind: Spanned<String>,
    pub(super) radius: Option<Spanned<f64>>,
    pub(super) min: Option<Spanned<[f64; 3]>>,
    pub(super) max: Option<Spanned<[f64; 3]>>,
    pub(super) height: Option<Spanned<[f64; 2]>>,
    pub(super) caps: Option<Spanned<bool>>,
    pub(super) file: Option<Spanned<String>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTransform {
    pub(super) translate: Option<Spanned<[f64; 3]>>,
    pub(super) rotate: Option<Spanned<[f64; 3]>>,
    pub(super) scale: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub(super) color: Option<Spanned<toml::Value>>,
    pub(super) kd: Option<Spanned<toml::Value>>,
    pub(super) ks: Option<Spanned<toml::Value>>,
    pub(super) shininess: Option<Spanned<toml::Value>>,
    pub(super) mirror: Option<Spanned<toml::Value>>,
    pub(super) ambient: Option<Spanned<f32>>,
    pub(super) emission: Option<Spanned<f32>>,
    pub(super) bump: Option<Spanned<toml::Value>>,
    pub(super) normal_map: Option<Spanned<toml::Value>>,
    pub(super) roughness: Option<Spanned<toml::Value>>,
    pub(super) ao: Option<Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFog {
    pub(super) min: [f64; 3],
    pub(super) max: [f64; 3],
    pub(super) density: Spanned<String>,
    pub(super) scale: Option<f64>,
    pub(super) sigma: Option<Spanned<f32>>,
    pub(super) color: Option<Spanned<toml::Value>>,
    pub(super) steps: Option<Spanned<u32>>,
}
