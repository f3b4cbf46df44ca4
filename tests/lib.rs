//! An independent oracle for 2-D paths.
//!
//! It reads a scenario file's obstacles straight from the TOML (not through
//! `fieldtree-collision`) and checks a path by testing points every 0.25 px
//! along it against the raw shapes, with its own point-in-polygon test. It
//! shares no code with the exact checker it audits.

use std::path::Path;

/// One obstacle as the oracle understands it: a convex polygon.
#[derive(Debug, Clone)]
pub struct RawPolygon {
    /// Vertices in file order (either winding).
    pub vertices: Vec<[f64; 2]>,
}

impl RawPolygon {
    /// Whether `p` is in the closed polygon: on the same side of every edge.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let n = self.vertices.len();
        let (mut pos, mut neg) = (false, false);
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
            pos |= cross > 0.0;
            neg |= cross < 0.0;
        }
        !(pos && neg)
    }
}

/// The raw map of a scenario file.
#[derive(Debug, Clone)]
pub struct RawMap {
    /// Lower corner of the bounds.
    pub min: [f64; 2],
    /// Upper corner of the bounds.
    pub max: [f64; 2],
    /// The obstacles.
    pub obstacles: Vec<RawPolygon>,
    /// `problem.start`.
    pub start: [f64; 2],
    /// `problem.goal`.
    pub goal: [f64; 2],
}

fn pair(v: &toml::Value) -> [f64; 2] {
    let a = v.as_array().expect("a coordinate pair");
    [a[0].as_float().unwrap(), a[1].as_float().unwrap()]
}

impl RawMap {
    /// Reads `world` and `problem` of a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let doc: toml::Table = text.parse().unwrap();
        let world = doc["world"].as_table().unwrap();
        let bounds = world["bounds"].as_table().unwrap();
        let obstacles = world
            .get("obstacles")
            .and_then(|o| o.as_array())
            .map(|list| {
                list.iter()
                    .map(|o| raw_polygon(o.as_table().unwrap()))
                    .collect()
            })
            .unwrap_or_default();
        let problem = doc["problem"].as_table().unwrap();
        Self {
            min: pair(&bounds["min"]),
            max: pair(&bounds["max"]),
            obstacles,
            start: pair(&problem["start"]),
            goal: pair(&problem["goal"]),
        }
    }

    /// Whether `p` is inside the bounds and outside every obstacle.
    pub fn free(&self, p: [f64; 2]) -> bool {
        p[0] >= self.min[0]
            && p[0] <= self.max[0]
            && p[1] >= self.min[1]
            && p[1] <= self.max[1]
            && !self.obstacles.iter().any(|o| o.contains(p))
    }

    /// The first point of `path`, sampled every `spacing` along each
    /// segment (ends included), that is not free; `None` when all are.
    pub fn first_collision(&self, path: &[[f64; 2]], spacing: f64) -> Option<[f64; 2]> {
        for w in path.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let steps = (len / spacing).ceil().max(1.0) as usize;
            for k in 0..=steps {
                let t = k as f64 / steps as f64;
                let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                if !self.free(p) {
                    return Some(p);
                }
            }
        }
        path.first().copied().filter(|p| !self.free(*p))
    }
}

fn raw_polygon(o: &toml::Table) -> RawPolygon {
    let vertices = match o["shape"].as_str().unwrap() {
        "rect" => {
            let (lo, hi) = (pair(&o["min"]), pair(&o["max"]));
            vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]]
        }
        "rotated_rect" => {
            let c = pair(&o["center"]);
            let s = pair(&o["size"]);
            let t = o["angle_deg"].as_float().unwrap().to_radians();
            let (u, v) = ([t.cos(), t.sin()], [-t.sin(), t.cos()]);
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|(i, j)| {
                    let (x, y) = (i * s[0] / 2.0, j * s[1] / 2.0);
                    [c[0] + x * u[0] + y * v[0], c[1] + x * u[1] + y * v[1]]
                })
                .collect()
        }
        "convex_polygon" => o["vertices"].as_array().unwrap().iter().map(pair).collect(),
        other => panic!("the oracle does not know shape {other}"),
    };
    RawPolygon { vertices }
}

/// The repository's `configs/` folder.
pub fn configs_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs")
}
