//! The README's gallery shows every preset, in catalogue order, and every
//! gallery picture it shows exists (`proctex gallery -o docs/gallery
//! --size 160` makes them).

use std::path::Path;

#[test]
fn the_readme_gallery_shows_every_preset_in_order() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let start = readme.find("## Gallery").expect("a Gallery section");
    let end = readme[start..]
        .find("\nScenes")
        .map_or(readme.len(), |e| start + e);
    let gallery = &readme[start..end];
    let shown: Vec<&str> = gallery
        .split("<img src=\"docs/gallery/")
        .skip(1)
        .filter_map(|s| s.split_once(".png\""))
        .map(|(name, _)| name)
        .collect();
    let presets: Vec<&str> = proctex_presets::all().iter().map(|p| p.name).collect();
    assert_eq!(shown, presets, "README gallery vs the preset catalogue");
    for name in shown {
        let png = root.join(format!("docs/gallery/{name}.png"));
        assert!(png.is_file(), "{} is missing", png.display());
    }
}

/// The README's Materials table shows every material preset (those with
/// `albedo`, `normal` and `roughness` outputs), in catalogue order, each as
/// its 2x2 tile and its sphere, and both pictures and the sphere's scene
/// file exist.
#[test]
fn the_readme_materials_table_shows_every_material_set_in_order() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let start = readme.find("### Materials").expect("a Materials section");
    let end = readme[start..]
        .find("\n## ")
        .map_or(readme.len(), |e| start + e);
    let table = &readme[start..end];
    let pictures: Vec<&str> = table
        .split("<img src=\"docs/gallery/")
        .skip(1)
        .filter_map(|s| s.split_once(".png\""))
        .map(|(name, _)| name)
        .collect();
    let materials: Vec<&str> = proctex_presets::all()
        .iter()
        .filter(|p| {
            let g = p.graph();
            ["albedo", "normal", "roughness"]
                .iter()
                .all(|n| g.outputs.iter().any(|o| o.name == *n))
        })
        .map(|p| p.name)
        .collect();
    assert!(materials.len() >= 12, "{materials:?}");
    let expected: Vec<String> = materials
        .iter()
        .flat_map(|m| [format!("{m}-tile"), format!("{m}-sphere")])
        .collect();
    assert_eq!(
        pictures, expected,
        "README Materials table vs the material presets"
    );
    for name in &expected {
        let png = root.join(format!("docs/gallery/{name}.png"));
        assert!(png.is_file(), "{} is missing", png.display());
    }
    for m in &materials {
        let scene = root.join(format!("docs/gallery/{m}-sphere.toml"));
        assert!(scene.is_file(), "{} is missing", scene.display());
    }
}
