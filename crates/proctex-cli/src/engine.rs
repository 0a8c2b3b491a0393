//! `proctex bake --engine NAME`: the conventions of a game engine or DCC
//! tool for a material's maps (docs/materials.md has the table with the
//! source of each convention).
//!
//! An engine sets the normal-map convention of every `normal_map` node
//! (OpenGL, +Y up, or DirectX, -Y: the green channel flipped) as if each
//! had `--set NODE.convention=...` before the user's own `--set`s, and may
//! pack scalar maps into the channels of one texture: occlusion /
//! roughness / metallic in one RGB "ORM" map (Unreal, Godot), or Unity
//! HDRP's RGBA mask map (metallic, occlusion, detail mask, smoothness). A
//! packed map replaces the separate files of the outputs it packs.

/// The engines `--engine` knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Engine {
    /// Unreal Engine: DirectX normals, ORM packing.
    Unreal,
    /// Unity (HDRP mask map; URP/Built-in read the same normals): OpenGL
    /// normals, RGBA mask map.
    Unity,
    /// Godot 4: OpenGL normals, ORM packing.
    Godot,
    /// Blender: OpenGL normals, every map separate.
    Blender,
}

/// Where one channel of a packed map comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Channel {
    /// An output (the first of these names the set has), or `default`
    /// where it has none.
    Output(&'static [&'static str], f32),
    /// One minus an output (smoothness from roughness), or `default`.
    OneMinus(&'static [&'static str], f32),
    /// A constant.
    Const(f32),
}

/// A packed map: its name (what `{output}` becomes) and channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Packing {
    /// The map's name in file names.
    pub name: &'static str,
    /// Its channels, R, G, B (and A).
    pub channels: &'static [Channel],
}

/// The names an occlusion output may have.
pub const AO: &[&str] = &["ao", "occlusion", "ambient_occlusion"];
/// The names of a roughness output.
pub const ROUGHNESS: &[&str] = &["roughness"];
/// The names of a metallic output.
pub const METALLIC: &[&str] = &["metallic", "metalness"];

/// ORM: occlusion, roughness, metallic in R, G, B (Unreal, Godot).
const ORM: Packing = Packing {
    name: "orm",
    channels: &[
        Channel::Output(AO, 1.0),
        Channel::Output(ROUGHNESS, 1.0),
        Channel::Output(METALLIC, 0.0),
    ],
};

/// Unity HDRP's mask map: metallic, occlusion, detail mask (1: details
/// everywhere), smoothness = 1 - roughness.
const MASK: Packing = Packing {
    name: "mask",
    channels: &[
        Channel::Output(METALLIC, 0.0),
        Channel::Output(AO, 1.0),
        Channel::Const(1.0),
        Channel::OneMinus(ROUGHNESS, 0.5),
    ],
};

impl Engine {
    /// The `convention` its normal maps take.
    #[must_use]
    pub fn normal_convention(self) -> &'static str {
        match self {
            Engine::Unreal => "directx",
            Engine::Unity | Engine::Godot | Engine::Blender => "opengl",
        }
    }

    /// The packed map it expects, if any.
    #[must_use]
    pub fn packing(self) -> Option<Packing> {
        match self {
            Engine::Unreal | Engine::Godot => Some(ORM),
            Engine::Unity => Some(MASK),
            Engine::Blender => None,
        }
    }

    /// `--set` overrides giving every `normal_map` node of `graph` this
    /// engine's convention.
    #[must_use]
    pub fn overrides(self, graph: &proctex_graph::Graph) -> Vec<String> {
        graph
            .nodes
            .iter()
            .filter(|n| n.spec.name == "normal_map")
            .map(|n| format!("{}.convention=\"{}\"", n.name, self.normal_convention()))
            .collect()
    }
}

impl Packing {
    /// The outputs of `names` this packing reads (each channel's first
    /// name present).
    #[must_use]
    pub fn sources<'a>(&self, names: &'a [String]) -> Vec<&'a str> {
        self.channels
            .iter()
            .filter_map(|c| match c {
                Channel::Output(alias, _) | Channel::OneMinus(alias, _) => names
                    .iter()
                    .find(|n| alias.contains(&n.as_str()))
                    .map(String::as_str),
                Channel::Const(_) => None,
            })
            .collect()
    }
}
