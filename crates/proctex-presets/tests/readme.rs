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
