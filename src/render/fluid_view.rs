//! A blob's visible surface SV as a dynamic kiss3d mesh, uploaded every frame.

use super::{textures, v3, Color, RenderError, RenderMode};
use crate::{Blob, RestShape, Vector};
use kiss3d::prelude::*;
use std::path::Path;

/// The wireframe's colour (mode A).
pub const WIRE_COLOR: Color = Color::new(1.0, 0.3, 0.05, 1.0);
/// The colour of SV's vertices (mode Z).
pub const VERTEX_COLOR: Color = Color::new(1.0, 0.5, 0.0, 1.0);
/// The glow of the lava's cracks (multiplies the emissive map; above 1 is HDR).
pub const LAVA_GLOW: Color = Color::new(2.2, 1.1, 0.45, 1.0);

/// The wireframe's width, pixels.
pub const WIRE_WIDTH: f32 = 1.5;
/// The size of SV's vertices, pixels.
pub const VERTEX_SIZE: f32 = 4.0;

/// One blob's SV in the scene: a dynamic mesh whose vertices are rewritten from
/// [`Blob::surface_vertices`] by [`FluidView::update`] (or from any vertices of the rest
/// mesh's layout, such as a flying rapier blob's posed rest mesh, by
/// [`FluidView::update_vertices`]), with normals recomputed.
///
/// The wireframe and vertex modes are drawn as lines and points every frame by
/// [`FluidView::draw`]: kiss3d 0.47 caches a mesh's edges and points the first time it draws
/// them and keys the cache on their count only, so a moving mesh's own wireframe stays where
/// it was first drawn.
pub struct FluidView {
    node: SceneNode3d,
    mode: RenderMode,
    visible: bool,
    vertex_count: usize,
    edges: Vec<[u32; 2]>,
}

/// SV's edges, each once.
fn unique_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut edges: Vec<[u32; 2]> = triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// UVs for a rest shape without any: its base points mapped onto the unit square.
fn planar_uvs(rest: &RestShape) -> Vec<Vec2> {
    let r = rest.radius().max(1e-6);
    rest.surface_vertices()
        .iter()
        .map(|p| Vec2::new(0.5 + 0.5 * p.x / r, 0.5 + 0.5 * p.z / r))
        .collect()
}

impl FluidView {
    /// Adds `blob`'s SV under `parent`, textured with `texture` (e.g. `Data/lava.png`: its
    /// bright cracks also glow), or plain lava-orange with `None`.
    pub fn new(
        parent: &mut SceneNode3d,
        blob: &Blob,
        texture: Option<&Path>,
    ) -> Result<Self, RenderError> {
        let mut view = Self::from_rest(parent, blob.rest(), texture)?;
        view.update(blob);
        Ok(view)
    }

    /// Adds a view of a blob of rest shape `rest` (its SV has the rest mesh's vertices and
    /// triangles), shown at rest until the first update. See [`FluidView::new`].
    pub fn from_rest(
        parent: &mut SceneNode3d,
        rest: &RestShape,
        texture: Option<&Path>,
    ) -> Result<Self, RenderError> {
        let vertices: Vec<Vec3> = rest.surface_vertices().iter().map(|v| v3(*v)).collect();
        let faces: Vec<[u32; 3]> = rest.surface_triangles().to_vec();
        let uvs: Vec<Vec2> = match rest.surface_uvs() {
            Some(uv) if uv.len() == vertices.len() => {
                uv.iter().map(|t| Vec2::new(t[0], 1.0 - t[1])).collect()
            }
            _ => planar_uvs(rest),
        };
        let vertex_count = vertices.len();
        let edges = unique_edges(&faces);
        let mesh = Rc::new(RefCell::new(GpuMesh3d::new(
            vertices,
            faces,
            None,
            Some(uvs),
            true,
        )));
        let mut node = parent
            .add_mesh(mesh, Vec3::ONE)
            .enable_backface_culling(false)
            .set_roughness(0.55)
            .set_metallic(0.0);
        match texture {
            Some(path) => {
                let (albedo, glow) = textures::lava_textures(path)?;
                node.set_color(WHITE);
                node.set_texture(albedo);
                node.set_emissive_map(glow);
                node.set_emissive(LAVA_GLOW);
            }
            None => {
                node.set_color(Color::new(0.9, 0.3, 0.05, 1.0));
                node.set_emissive(Color::new(0.3, 0.08, 0.0, 1.0));
            }
        }
        let mut view = Self {
            node,
            mode: RenderMode::Textured,
            visible: true,
            vertex_count,
            edges,
        };
        view.apply_mode();
        Ok(view)
    }

    /// Uploads `blob`'s current SV (positions, then normals recomputed).
    pub fn update(&mut self, blob: &Blob) {
        self.update_vertices(blob.surface_vertices());
    }

    /// Uploads SV's vertices `sv`, m (one per rest-mesh vertex, in its order), then
    /// recomputes the normals.
    pub fn update_vertices(&mut self, sv: &[Vector]) {
        if sv.len() != self.vertex_count {
            log::warn!(
                "frf::render: blob has {} vertices, its view {}",
                sv.len(),
                self.vertex_count
            );
            return;
        }
        self.node.modify_vertices(&mut |c: &mut Vec<Vec3>| {
            for (dst, src) in c.iter_mut().zip(sv) {
                *dst = v3(*src);
            }
        });
        self.node.recompute_normals();
    }

    /// Switches how SV is drawn.
    pub fn set_mode(&mut self, mode: RenderMode) {
        if mode != self.mode {
            self.mode = mode;
            self.apply_mode();
        }
    }

    /// The current render mode.
    pub fn mode(&self) -> RenderMode {
        self.mode
    }

    /// Shows or hides the blob.
    pub fn set_visible(&mut self, visible: bool) {
        self.visible = visible;
        self.apply_mode();
    }

    /// Queues SV's edges (wireframe mode) or vertices (vertex mode) of `blob` for the next
    /// frame; nothing in textured mode. Call it every frame.
    pub fn draw(&self, window: &mut Window, blob: &Blob) {
        self.draw_vertices(window, blob.surface_vertices());
    }

    /// [`FluidView::draw`] for SV's vertices `sv`, m.
    pub fn draw_vertices(&self, window: &mut Window, sv: &[Vector]) {
        if !self.visible {
            return;
        }
        match self.mode {
            RenderMode::Textured => {}
            RenderMode::Wireframe => {
                for &[a, b] in &self.edges {
                    if let (Some(a), Some(b)) = (sv.get(a as usize), sv.get(b as usize)) {
                        window.draw_line(v3(*a), v3(*b), WIRE_COLOR, WIRE_WIDTH, false);
                    }
                }
            }
            RenderMode::Vertices => {
                for v in sv {
                    window.draw_point(v3(*v), VERTEX_COLOR, VERTEX_SIZE);
                }
            }
        }
    }

    /// Colours a view made without a texture (e.g. glue or mud): `color`, with no glow.
    pub fn set_plain_color(&mut self, color: Color) {
        self.node.set_color(color);
        self.node.set_emissive(Color::new(0.0, 0.0, 0.0, 1.0));
    }

    /// The scene node, for anything this view does not wrap.
    pub fn node_mut(&mut self) -> &mut SceneNode3d {
        &mut self.node
    }

    /// The mesh itself is only drawn textured; [`FluidView::draw`] does the other modes.
    fn apply_mode(&mut self) {
        let shown = self.visible && self.mode == RenderMode::Textured;
        self.node.set_visible(shown);
    }
}
