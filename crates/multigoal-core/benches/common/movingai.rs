//! The shared MovingAI benchmark data beside the project, for the benches and the integration
//! tests that use it (each includes this file with `#[path]`): absent data means `None`, so
//! the caller skips with a note.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use multigoal_core::map::collision::CollisionModel;
use multigoal_core::map::grid::OccupancyGrid;

/// The `movingai` folder of the shared data.
pub fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/movingai")
}

/// The map `maps/NAME.map` at clearance 0.5 (no corner cutting), if the data are present.
pub fn movingai(name: &str) -> Option<CollisionModel> {
    let text = std::fs::read_to_string(data().join("maps").join(format!("{name}.map"))).ok()?;
    let rows: Vec<&str> = text.lines().skip_while(|l| l.trim() != "map").skip(1).collect();
    let (w, h) = (rows[0].len(), rows.len());
    let blocked = rows.iter().flat_map(|r| r.chars().map(|c| !matches!(c, '.' | 'G' | 'S'))).collect();
    let grid = OccupancyGrid::new(w, h, blocked, w * h).expect("a valid MovingAI map");
    Some(CollisionModel::new(Arc::new(grid), 0.5).expect("clearance 0.5"))
}
