//! Texture tables (`{ texture = ..., mapping = ... }`, `{ solid = ... }`)
//! as material parameters: presets by name, image files, texture
//! descriptions (embedded or files), mappings and solid placement.

use super::ctx::{Ctx, Res};
use super::values::{as_f64, as_scale3, as_vec, as_vec3};
use crate::error::RenderError;
use crate::texture::library::{self, lookup_2d, lookup_3d, Tex2, Tex3};
use crate::texture::{Bump, ColorParam, Mapping, MappingKind, NormalMap, ScalarParam};
use glam::{DAffine3, DMat3, DQuat, DVec2, DVec3, EulerRot, Vec3};
use std::ops::Range;
use std::sync::Arc;
use toml::Spanned;

pub(super) const MAPPINGS: [&str; 5] = ["uv", "planar", "cylindrical", "spherical", "box"];

/// The rotation taking `axis` (`x`, `y`, `z`) of object space to the
/// texture-space axis a mapping projects along.
pub(super) fn axis_frame(axis: &str, planar: bool) -> Option<DMat3> {
    // Columns: where object x, y, z go in texture space.
    Some(match (axis, planar) {
        // Planar projects onto texture z = 0 (st = (x, -y)).
        ("z", true) => DMat3::IDENTITY,
        // Floor: st = (x, z).
        ("y", true) => DMat3::from_cols(DVec3::X, DVec3::Z, DVec3::NEG_Y),
        // Wall facing +x: st = (-z, -y).
        ("x", true) => DMat3::from_cols(DVec3::Z, DVec3::Y, DVec3::NEG_X),
        // Cylindrical / spherical run around texture y.
        ("y", false) => DMat3::IDENTITY,
        ("z", false) => DMat3::from_cols(DVec3::X, DVec3::NEG_Z, DVec3::Y),
        ("x", false) => DMat3::from_cols(DVec3::Y, DVec3::NEG_X, DVec3::Z),
        _ => return None,
    })
}

impl Ctx<'_> {
    pub(super) fn color_param(&self, v: &Spanned<toml::Value>, key: &str) -> Res<ColorParam> {
        if v.get_ref().is_table() {
            let (src, _) = self.tex_source(v, &[], key)?;
            Ok(match src {
                Source::Mapped(mapping, t) => ColorParam::Mapped {
                    mapping,
                    tex: t.color,
                },
                Source::Solid(m, t) => ColorParam::Solid {
                    texture_from_object: m,
                    tex: t.color,
                },
            })
        } else {
            Ok(ColorParam::Const(self.color(v)?))
        }
    }

    pub(super) fn scalar_param(
        &self,
        v: &Spanned<toml::Value>,
        key: &str,
        default_range: (f32, f32),
    ) -> Res<ScalarParam> {
        if let Some(x) = as_f64(v.get_ref()) {
            if !x.is_finite() {
                return Err(self.err(v.span(), "must be finite", None));
            }
            return Ok(ScalarParam::Const(x as f32));
        }
        if !v.get_ref().is_table() {
            return Err(self.err(v.span(), "expected a number or a texture table", None));
        }
        let (src, t) = self.tex_source(v, &["range"], key)?;
        let range = match t.get("range") {
            Some(r) => {
                let a = as_vec(r, 2)
                    .ok_or_else(|| self.err(v.span(), "`range` must be [lo, hi]", None))?;
                if !a.iter().all(|x| x.is_finite()) {
                    return Err(self.err(v.span(), "`range` must be finite", None));
                }
                (a[0] as f32, a[1] as f32)
            }
            None => default_range,
        };
        Ok(match src {
            Source::Mapped(mapping, t) => ScalarParam::Mapped {
                mapping,
                tex: t.scalar,
                range,
            },
            Source::Solid(m, t) => ScalarParam::Solid {
                texture_from_object: m,
                tex: t.scalar,
                range,
            },
        })
    }

    pub(super) fn bump(&self, v: &Spanned<toml::Value>) -> Res<Bump> {
        if !v.get_ref().is_table() {
            return Err(self.err(
                v.span(),
                "`bump` must be a texture table with `strength`",
                None,
            ));
        }
        let t = v.get_ref().as_table().expect("checked");
        let strength = match t.get("strength") {
            Some(s) => as_f64(s)
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.err(v.span(), "`strength` must be a finite number", None))?,
            None => 0.05,
        };
        let mut stripped = v.get_ref().clone();
        stripped.as_table_mut().expect("table").remove("strength");
        let height = self.scalar_param(
            &Spanned::new(v.span(), stripped),
            "material.bump",
            (0.0, 1.0),
        )?;
        Ok(Bump { height, strength })
    }

    pub(super) fn normal_map(&self, v: &Spanned<toml::Value>) -> Res<NormalMap> {
        let (src, t) = self.tex_source(v, &["strength"], "material.normal_map")?;
        let strength = match t.get("strength") {
            Some(s) => as_f64(s)
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.err(v.span(), "`strength` must be a finite number", None))?,
            None => 1.0,
        };
        match src {
            Source::Mapped(mapping, t) => Ok(NormalMap {
                mapping,
                tex: t.color,
                strength,
            }),
            Source::Solid(..) => Err(self.err(
                v.span(),
                "a normal map needs a 2D `texture`, not a `solid`",
                None,
            )),
        }
    }

    /// Interprets a texture table: `texture` + mapping keys, or `solid` +
    /// placement keys. `extra` lists the caller's own keys.
    pub(super) fn tex_source<'t>(
        &self,
        v: &'t Spanned<toml::Value>,
        extra: &[&str],
        key: &str,
    ) -> Res<(Source, &'t toml::Table)> {
        let span = v.span();
        let t = v
            .get_ref()
            .as_table()
            .ok_or_else(|| self.err(span.clone(), "expected a texture table", None))?;
        let str_of = |k: &str| -> Res<Option<&str>> {
            match t.get(k) {
                None => Ok(None),
                Some(toml::Value::String(s)) => Ok(Some(s.as_str())),
                Some(_) => Err(self.err(
                    self.key_span(span.clone(), k),
                    format!("`{k}` must be a string"),
                    None,
                )),
            }
        };
        let placement = |planar_axis: Option<&str>, planar: bool, scaled: bool| -> Res<DAffine3> {
            let scale = match t.get("scale").filter(|_| scaled) {
                None => DVec3::ONE,
                Some(s) => as_scale3(s)
                    .filter(|s| s.is_finite() && s.cmpne(DVec3::ZERO).all())
                    .ok_or_else(|| {
                        self.err(
                            self.key_span(span.clone(), "scale"),
                            "`scale` must be a non-zero number or [x, y, z]",
                            None,
                        )
                    })?,
            };
            let rot = match t.get("rotate") {
                None => DVec3::ZERO,
                Some(r) => as_vec3(r).ok_or_else(|| {
                    self.err(span.clone(), "`rotate` must be [x, y, z] degrees", None)
                })?,
            };
            let tr = match t.get("translate") {
                None => DVec3::ZERO,
                Some(r) => as_vec3(r)
                    .ok_or_else(|| self.err(span.clone(), "`translate` must be [x, y, z]", None))?,
            };
            if !(rot.is_finite() && tr.is_finite()) {
                return Err(self.err(
                    span.clone(),
                    "texture placement has a NaN or infinite entry",
                    None,
                ));
            }
            let r = rot * (std::f64::consts::PI / 180.0);
            let q = DQuat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
            let frame = match planar_axis {
                Some(a) => axis_frame(a, planar).ok_or_else(|| {
                    self.err(
                        self.key_span(span.clone(), "axis"),
                        format!("`axis` must be \"x\", \"y\" or \"z\", got '{a}'"),
                        None,
                    )
                })?,
                None => DMat3::IDENTITY,
            };
            Ok(DAffine3::from_translation(tr)
                * DAffine3::from_mat3(frame * DMat3::from_diagonal(scale) * DMat3::from_quat(q)))
        };
        match (str_of("texture")?, str_of("solid")?) {
            (Some(_), Some(_)) => Err(self.err(
                span,
                "give either `texture` (2D) or `solid` (3D), not both",
                None,
            )),
            (None, None) => Err(self.err(
                span,
                "a texture table needs `texture = NAME` (2D) or `solid = NAME` (3D)",
                None,
            )),
            (Some(name), None) => {
                let mapping_name = str_of("mapping")?.unwrap_or("uv");
                let is_uv = mapping_name == "uv";
                let is_image = is_image_path(name);
                let is_graph = self.is_graph(name) || is_preset_output(name, t);
                let mut allowed: Vec<&str> = vec!["texture", "mapping", "scale", "offset"];
                if is_image {
                    allowed.extend(["filter", "wrap", "border", "mipmap", "data"]);
                }
                if is_graph {
                    allowed.push("output");
                }
                if !is_uv {
                    allowed.extend(["rotate", "translate", "axis"]);
                }
                allowed.extend_from_slice(extra);
                self.check_keys(span.clone(), t, &allowed)?;
                let axis = str_of("axis")?;
                let st_scale = match t.get("scale") {
                    None => DVec2::ONE,
                    Some(s) => as_f64(s)
                        .map(DVec2::splat)
                        .or_else(|| as_vec(s, 2).map(|a| DVec2::new(a[0], a[1])))
                        .filter(|s| s.is_finite())
                        .ok_or_else(|| {
                            self.err(
                                self.key_span(span.clone(), "scale"),
                                "`scale` (texture repeats) must be a number or [ss, st]",
                                None,
                            )
                        })?,
                };
                let st_offset = match t.get("offset") {
                    None => DVec2::ZERO,
                    Some(s) => as_vec(s, 2)
                        .map(|a| DVec2::new(a[0], a[1]))
                        .filter(|s| s.is_finite())
                        .ok_or_else(|| {
                            self.err(
                                self.key_span(span.clone(), "offset"),
                                "`offset` must be [ds, dt]",
                                None,
                            )
                        })?,
                };
                let kind = match MappingKind::ALL.iter().find(|k| k.name() == mapping_name) {
                    Some(k) => *k,
                    None => {
                        return Err(self.name_err(
                            self.key_span(span.clone(), "mapping"),
                            "mapping",
                            mapping_name,
                            &MAPPINGS,
                        ))
                    }
                };
                let placed = match kind {
                    MappingKind::Uv => DAffine3::IDENTITY,
                    MappingKind::Planar => placement(Some(axis.unwrap_or("z")), true, false)?,
                    MappingKind::Cylindrical | MappingKind::Spherical => {
                        placement(Some(axis.unwrap_or("y")), false, false)?
                    }
                    MappingKind::Box => placement(None, false, false)?,
                };
                let mapping = Mapping::new(kind)
                    .with_transform(placed)
                    .with_st(st_scale, st_offset);
                let name_span = self.value_span(span.clone(), name);
                let tex = if is_image {
                    self.image_texture(name_span, name, t, &format!("{key}.texture"))?
                } else if is_graph {
                    let (g, output) =
                        self.graph(name_span.clone(), name, t, &format!("{key}.texture"))?;
                    library::graph_2d(&g, output, self.seed).map_err(|e| {
                        self.graph_err(name_span, &format!("{key}.texture"), name, e)
                    })?
                } else {
                    self.lookup(name_span, lookup_2d(name, self.seed))?
                };
                Ok((Source::Mapped(mapping, tex), t))
            }
            (None, Some(name)) => {
                let mut allowed = vec!["solid", "scale", "rotate", "translate"];
                if self.is_graph(name) || is_preset_output(name, t) {
                    allowed.push("output");
                }
                allowed.extend_from_slice(extra);
                self.check_keys(span.clone(), t, &allowed)?;
                let m = placement(None, false, true)?;
                let tex = self.solid(
                    self.value_span(span.clone(), name),
                    name,
                    t,
                    &format!("{key}.solid"),
                )?;
                Ok((Source::Solid(m, tex), t))
            }
        }
    }

    /// An image file as a table texture: `filter` (default bilinear), `wrap`
    /// (default repeat), `border` colour, `mipmap` (default true), `data`
    /// (default false: decode sRGB; true: the texels are linear data).
    pub(super) fn image_texture(
        &self,
        span: Range<usize>,
        name: &str,
        t: &toml::Table,
        key: &str,
    ) -> Res<Tex2> {
        use proctex::table::{ColorSpace, Filter, Wrap, WrapMode, FILTER_NAMES, WRAP_NAMES};
        let get_str = |k: &str, default: &'static str| -> Res<String> {
            match t.get(k) {
                None => Ok(default.to_owned()),
                Some(toml::Value::String(s)) => Ok(s.clone()),
                Some(_) => Err(self.err(span.clone(), format!("`{k}` must be a string"), None)),
            }
        };
        let get_bool = |k: &str, default: bool| -> Res<bool> {
            match t.get(k) {
                None => Ok(default),
                Some(toml::Value::Boolean(b)) => Ok(*b),
                Some(_) => {
                    Err(self.err(span.clone(), format!("`{k}` must be true or false"), None))
                }
            }
        };
        let filter_name = get_str("filter", "bilinear")?;
        let filter: Filter = filter_name.parse().map_err(|_| {
            let names: Vec<&str> = FILTER_NAMES.split(", ").collect();
            self.name_err(span.clone(), "filter", &filter_name, &names)
        })?;
        let wrap_name = get_str("wrap", "repeat")?;
        let wrap: Wrap = wrap_name.parse().map_err(|_| {
            let names: Vec<&str> = WRAP_NAMES.split(", ").collect();
            self.name_err(span.clone(), "wrap mode", &wrap_name, &names)
        })?;
        let border = match t.get("border") {
            None => Vec3::ZERO,
            Some(b) => self.color(&Spanned::new(span.clone(), b.clone()))?,
        };
        let space = if get_bool("data", false)? {
            ColorSpace::Linear
        } else {
            ColorSpace::Srgb
        };
        let path = self.base.join(name);
        let img = proctex::table::load(&path, Some(space)).map_err(|e| {
            self.err_caused(
                span.clone(),
                format!("`{key}`: texture '{name}' fails to load: {e}"),
                None,
                Some(e.into()),
            )
        })?;
        let tex = Arc::new(crate::texture::ImageTexture::new(
            img.texture,
            filter,
            WrapMode::uniform(wrap).with_border(border.extend(1.0)),
            get_bool("mipmap", true)?,
        ));
        Ok(Tex2 {
            color: tex.clone(),
            scalar: tex,
        })
    }

    /// Whether texture `name` is a description: embedded in the scene
    /// (`[texture.NAME]`, which shadows a preset of the same name) or a
    /// `.toml` file.
    pub(super) fn is_graph(&self, name: &str) -> bool {
        self.graphs.contains_key(name) || name.to_ascii_lowercase().ends_with(".toml")
    }

    /// The checked description `name` (embedded or a file relative to the
    /// scene) and the `output` the table picks.
    pub(super) fn graph<'t>(
        &self,
        span: Range<usize>,
        name: &str,
        t: &'t toml::Table,
        key: &str,
    ) -> Res<(std::borrow::Cow<'_, proctex_graph::Graph>, Option<&'t str>)> {
        let output = match t.get("output") {
            None => None,
            Some(toml::Value::String(s)) => Some(s.as_str()),
            Some(_) => {
                return Err(self.err(
                    self.key_span(span, "output"),
                    "`output` must be a string (an output name of the description)",
                    None,
                ))
            }
        };
        if let Some(g) = self.graphs.get(name) {
            return Ok((std::borrow::Cow::Borrowed(g), output));
        }
        if is_preset_output(name, t) {
            if let Ok(p) = proctex_presets::find(name) {
                return Ok((std::borrow::Cow::Owned(p.graph()), output));
            }
        }
        let path = self.base.join(name);
        let src =
            proctex::input::read_text_capped(&path, proctex::input::TEXT_CAP, "description files")
                .map_err(|e| {
                    self.err_caused(
                        span.clone(),
                        format!(
                            "`{key}`: cannot read texture file '{}': {e}",
                            path.display()
                        ),
                        Some("description paths are relative to the scene file".into()),
                        Some(e.into()),
                    )
                })?;
        self.files.borrow_mut().push(name.to_owned());
        let ovr: Vec<_> = self
            .graph_overrides(name)
            .into_iter()
            .filter(|o| o.start.is_some())
            .collect();
        let mut g = proctex_graph::Graph::parse_with(&path.display().to_string(), &src, &[], &ovr)
            .map_err(|e| self.graph_err(span, key, name, e))?;
        // The description's own relative paths (image nodes) are relative
        // to its folder.
        g.base_dir = Some(proctex_graph::parse::base_dir_of(&path));
        Ok((std::borrow::Cow::Owned(g), output))
    }

    pub(super) fn graph_err(
        &self,
        span: Range<usize>,
        key: &str,
        name: &str,
        e: proctex_graph::GraphError,
    ) -> RenderError {
        RenderError::TextureGraph {
            location: self.location(span.start),
            key: key.to_owned(),
            name: name.to_owned(),
            source: Box::new(e),
        }
    }

    /// A solid texture: an embedded or file description evaluated at 3D
    /// points, else a name from [`library::lookup_3d`].
    pub(super) fn solid(
        &self,
        span: Range<usize>,
        name: &str,
        t: &toml::Table,
        key: &str,
    ) -> Res<Tex3> {
        if self.is_graph(name) || is_preset_output(name, t) {
            let (g, output) = self.graph(span.clone(), name, t, key)?;
            return library::graph_3d(&g, output, self.seed)
                .map_err(|e| self.graph_err(span, key, name, e));
        }
        lookup_3d(name, self.seed).map_err(|e| self.lookup_err(span, e, HINT_3D))
    }
}

/// Help line for an unknown 2D texture name.
pub(super) const HINT_2D: &str = "`proctex list` shows the 2D textures; a `[texture.NAME]` table or a .toml/.png path also works";
/// Help line for an unknown solid texture name.
pub(super) const HINT_3D: &str = "a solid is one of the names above, a `[texture.NAME]` table or a .toml description file evaluated at 3D points";

/// Whether `name` is a preset used with an `output` key: then it is read as
/// its description file, whose named outputs can be picked (a material
/// set's `albedo`, `roughness`, ...); without `output` a preset is the
/// library's texture of that name, as before.
fn is_preset_output(name: &str, t: &toml::Table) -> bool {
    t.contains_key("output")
        && !is_image_path(name)
        && !name.to_ascii_lowercase().ends_with(".toml")
        && proctex_presets::source(name).is_some()
}

pub(super) fn is_image_path(name: &str) -> bool {
    let l = name.to_ascii_lowercase();
    [".png", ".jpg", ".jpeg", ".exr"]
        .iter()
        .any(|e| l.ends_with(e))
}

pub(super) enum Source {
    Mapped(Mapping, Tex2),
    Solid(DAffine3, Tex3),
}
