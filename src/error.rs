//! Typed errors. Every error names what was wrong: the parameter, the file and line, or the
//! mesh vertices, so a user can fix the input without reading the crate's code.

use std::path::PathBuf;

/// A model parameter with a bad or out-of-range value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter `{key}` = {value}: {reason}")]
pub struct ParamError {
    /// The parameter's name, as in the config files (`adhesion`, `max_repulsion`, ...).
    pub key: String,
    /// The offending value, as text.
    pub value: String,
    /// What is wrong with it, including the allowed range.
    pub reason: String,
}

impl ParamError {
    pub(crate) fn new(key: &str, value: impl ToString, reason: impl Into<String>) -> Self {
        // A value pasted by mistake (a whole file on one line) is quoted, not echoed.
        Self {
            key: crate::io::text::clip(key, 80),
            value: crate::io::text::clip(&value.to_string(), 80),
            reason: reason.into(),
        }
    }
}

/// A rest mesh that the inverse setup cannot turn into a blob (it is not a cap).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// The mesh has no vertices or no triangles.
    #[error("the rest mesh is empty: {vertices} vertices, {triangles} triangles")]
    Empty {
        /// Vertex count.
        vertices: usize,
        /// Triangle count.
        triangles: usize,
    },
    /// Some vertex coordinates are NaN or infinite.
    #[error("the rest mesh has non-finite coordinates at vertices {vertices:?}")]
    NonFinite {
        /// Indices (0-based) of the offending vertices.
        vertices: Vec<usize>,
    },
    /// A triangle refers to a vertex that does not exist.
    #[error("triangle {triangle} refers to vertex {vertex}, but the mesh has {count} vertices")]
    BadIndex {
        /// Triangle index (0-based).
        triangle: usize,
        /// The index it names.
        vertex: u32,
        /// Vertex count.
        count: usize,
    },
    /// Two vertices project onto the same point of the base plane: the mesh is not a cap.
    #[error("not a cap: vertices {a} and {b} project onto the same base point ({x}, {z})")]
    CoincidentProjection {
        /// First vertex (0-based).
        a: usize,
        /// Second vertex (0-based).
        b: usize,
        /// Base-plane x of the shared projection, m.
        x: f32,
        /// Base-plane z of the shared projection, m.
        z: f32,
    },
    /// A triangle seen from above faces the other way from the rest: the surface folds over.
    #[error(
        "not a cap: triangle {triangle} (vertices {vertices:?}) folds over when seen from above"
    )]
    Folded {
        /// Triangle index (0-based).
        triangle: usize,
        /// Its three vertices (0-based).
        vertices: [u32; 3],
    },
    /// A triangle is vertical (zero area seen from above).
    #[error("not a cap: triangle {triangle} (vertices {vertices:?}) is vertical seen from above")]
    Vertical {
        /// Triangle index (0-based).
        triangle: usize,
        /// Its three vertices (0-based).
        vertices: [u32; 3],
    },
    /// Every vertex lies on the base plane: there is no thickness, so no volume.
    #[error(
        "the rest mesh is flat: every vertex lies on the base plane, so the blob has no volume"
    )]
    Flat,
    /// A generated cap's sizes make no cap.
    #[error(
        "no cap of radius {radius} m, height {height} m, {rings} rings and {vertex_count} \
         vertices: radius and height must be > 0 and finite, rings in [1, {max_rings}], \
         vertex_count at most {max_points}, and every ring needs 3 vertices (vertex_count at \
         least about 1.25 rings (rings + 1) + 1)",
        max_rings = crate::generate::MAX_CAP_RINGS,
        max_points = crate::blob::MAX_BLOB_POINTS
    )]
    CapSize {
        /// The cap's radius, m.
        radius: f32,
        /// Its height, m.
        height: f32,
        /// Its ring count.
        rings: usize,
        /// Its vertex count.
        vertex_count: usize,
    },
    /// The surface mesh a control mesh drives is not a cap (its vertices are named).
    #[error("the surface mesh: {0}")]
    SurfaceMesh(Box<SetupError>),
    /// The control mesh and the surface mesh it drives do not cover the same footprint.
    #[error(
        "mismatched footprints: {mesh} mesh vertex {vertex} lies {distance} m outside the other \
         mesh's footprint (at most {limit} m, the control points' mean spacing)"
    )]
    FootprintMismatch {
        /// Which mesh the vertex is in: `surface` or `control`.
        mesh: &'static str,
        /// The vertex (0-based, in that mesh).
        vertex: usize,
        /// How far outside the other mesh's footprint it lies, seen from above, m.
        distance: f32,
        /// The largest distance allowed, m.
        limit: f32,
    },
}

impl SetupError {
    /// The vertices (0-based) that the error names.
    pub fn vertices(&self) -> Vec<usize> {
        match self {
            SetupError::NonFinite { vertices } => vertices.clone(),
            SetupError::CoincidentProjection { a, b, .. } => vec![*a, *b],
            SetupError::Folded { vertices, .. } | SetupError::Vertical { vertices, .. } => {
                vertices.iter().map(|&v| v as usize).collect()
            }
            SetupError::SurfaceMesh(inner) => inner.vertices(),
            SetupError::FootprintMismatch { vertex, .. } => vec![*vertex],
            _ => Vec::new(),
        }
    }
}

/// A config or scene file that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{}: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A line that is not `parameter=value`.
    #[error("{}:{line}: expected `parameter=value`, found `{text}`", file.display())]
    Syntax {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// The line's text.
        text: String,
    },
    /// A key that the file's reader does not know.
    #[error("{}:{line}: unknown parameter `{key}`{hint}", file.display())]
    UnknownKey {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// The key.
        key: String,
        /// " (did you mean ...?)" or empty.
        hint: String,
    },
    /// A key given twice in one file.
    #[error("{}:{line}: parameter `{key}` is set again (first on line {first})", file.display())]
    Duplicate {
        /// The file.
        file: PathBuf,
        /// Line number (1-based).
        line: usize,
        /// The key.
        key: String,
        /// Where it was first set.
        first: usize,
    },
    /// A value that does not parse or is out of range.
    #[error("{}:{line}: {source}", file.display())]
    Value {
        /// The file.
        file: PathBuf,
        /// Line number (1-based) of the offending key.
        line: usize,
        /// What is wrong with the value.
        source: ParamError,
    },
    /// The file as a whole cannot be used: it is not UTF-8 text, it is too large, or (with no
    /// line to blame) what it describes cannot be built.
    #[error("{}{}: {reason}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Text {
        /// The file.
        file: PathBuf,
        /// The first line that is not UTF-8, when that is the fault.
        line: Option<usize>,
        /// What is wrong.
        reason: String,
    },
    /// A key the file must set is not set.
    #[error("{}: `{key}` is not set (add a line `{key} = {example}`)", file.display())]
    Missing {
        /// The file.
        file: PathBuf,
        /// The key.
        key: &'static str,
        /// A value to show in the hint.
        example: &'static str,
    },
    /// The file's values together are invalid, and no line of the file set the key named.
    #[error("{}: {source}", file.display())]
    Invalid {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        source: ParamError,
    },
    /// A file that the config refers to could not be loaded.
    #[error("{}:{line}: {message}", file.display())]
    Reference {
        /// The config file.
        file: PathBuf,
        /// Line of the reference.
        line: usize,
        /// What failed.
        message: String,
    },
}

/// An OBJ file that cannot be loaded as a mesh.
#[derive(Debug, thiserror::Error)]
pub enum MeshFileError {
    /// tobj failed to read or parse the file.
    #[error("{}: {message}", file.display())]
    Load {
        /// The file.
        file: PathBuf,
        /// tobj's message.
        message: String,
    },
    /// The file holds no triangles.
    #[error("{}: the file holds no triangles", file.display())]
    NoTriangles {
        /// The file.
        file: PathBuf,
    },
    /// The mesh is not a valid cap for a blob.
    #[error("{}: {source}{locations}", file.display())]
    Setup {
        /// The file.
        file: PathBuf,
        /// Why the inverse setup refused it (vertex numbers count from 0 in load order).
        source: SetupError,
        /// Where the named vertices stand in the file: " (OBJ vertex 4 on line 7, ...)".
        locations: String,
    },
    /// The mesh is not a valid terrain.
    #[error("{}: {message}", file.display())]
    Terrain {
        /// The file.
        file: PathBuf,
        /// What parry said.
        message: String,
    },
    /// Writing the file failed.
    #[error("{}: {source}", file.display())]
    Write {
        /// The file.
        file: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
}

/// A terrain that cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerrainError {
    /// A heightmap needs at least 2 x 2 samples and a positive size.
    #[error("terrain parameter `{key}` = {value}: {reason}")]
    Param {
        /// The parameter.
        key: &'static str,
        /// Its value.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// A height came out non-finite.
    #[error("the terrain height is not finite at sample ({row}, {col})")]
    NonFinite {
        /// Row (along z).
        row: usize,
        /// Column (along x).
        col: usize,
    },
    /// parry refused the triangle mesh.
    #[error("invalid terrain mesh: {0}")]
    Mesh(String),
}

/// Why a blob could not be built on a surface.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BlobError {
    /// The parameters are invalid.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Some control points found no surface below them.
    #[error("no sliding surface below control points {points:?} (showing at most 8 of {count})")]
    NoSurface {
        /// The first few control points (0-based) that found no surface.
        points: Vec<usize>,
        /// How many found none.
        count: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cap's size error names the upper bounds too: the most rings and vertices.
    #[test]
    fn cap_size_names_its_upper_bounds() {
        let e = SetupError::CapSize {
            radius: 1.0,
            height: 0.5,
            rings: 300,
            vertex_count: 200_000,
        }
        .to_string();
        assert!(e.contains("rings in [1, 250]"), "{e}");
        assert!(e.contains("vertex_count at most 100000"), "{e}");
    }
}
