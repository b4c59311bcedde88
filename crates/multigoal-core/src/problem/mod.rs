//! Stage 2, the problem: goals, starts and settings checked once against the map. A problem
//! that exists is valid; the planners take problems and never check their input again.

pub mod goals;
pub mod spacing;
pub mod starts;

use std::sync::Arc;

use crate::cell::Cell;
use crate::error::{PlanError, PointProblem, Result};
use crate::map::collision::CollisionModel;
use crate::options::FleetMode;
use crate::settings::{FleetSettings, TourSettings};
use goals::{validate_goals, validate_point, MAX_GOALS};
use starts::{default_starts, validate_starts};

/// A single-robot tour through at least two valid goals.
#[derive(Debug, Clone)]
pub struct TourProblem {
    model: Arc<CollisionModel>,
    goals: Vec<Cell>,
    settings: TourSettings,
}

impl TourProblem {
    /// Checks the settings and the goals (see [`validate_goals`]).
    ///
    /// # Errors
    /// The first invalid setting or goal.
    pub fn new(model: Arc<CollisionModel>, goals: Vec<Cell>, settings: TourSettings) -> Result<Self> {
        settings.validate()?;
        validate_goals(&model, &goals, 2)?;
        Ok(Self { model, goals, settings })
    }

    /// The collision model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The goals, as given.
    pub fn goals(&self) -> &[Cell] {
        &self.goals
    }

    /// The settings.
    pub fn settings(&self) -> &TourSettings {
        &self.settings
    }
}

/// Where the robots of a fleet start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Starts {
    /// These cells, one per robot.
    Given(Vec<Cell>),
    /// This many cells drawn with the seed (free, in the goals' region, spaced, no goal).
    Random(usize),
}

/// A fleet: valid goals, valid and spaced starts, and the collision model of a robot disk,
/// at clearance `max(clearance, robot radius)`. In assigned mode, each robot's own goals.
#[derive(Debug, Clone)]
pub struct FleetProblem {
    model: Arc<CollisionModel>,
    goals: Vec<Cell>,
    starts: Vec<Cell>,
    radius: f64,
    settings: FleetSettings,
    assigned: Option<Vec<Vec<usize>>>,
}

/// One robot of an assigned fleet: where it starts and the goals it must visit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotGoals {
    /// Its start cell.
    pub start: Cell,
    /// Its goals, in the order given.
    pub goals: Vec<Cell>,
}

impl FleetProblem {
    /// Checks the settings, the goals and the starts (or draws them).
    ///
    /// # Errors
    /// The first invalid setting, goal or start; [`PlanError::NotEnoughFreeCells`] or
    /// [`PlanError::InvalidParameter`] when random starts do not fit.
    pub fn new(model: Arc<CollisionModel>, goals: Vec<Cell>, starts: Starts, settings: FleetSettings) -> Result<Self> {
        settings.tour.validate()?;
        let radius = settings.radius_at(model.clearance());
        if settings.mode == FleetMode::Assigned && !matches!(starts, Starts::Given(_)) {
            return Err(PlanError::InvalidParameter {
                name: "mode",
                message: "assigned mode needs each robot's start and goals (a tasks file or a MAPF scenario)"
                    .to_string(),
            });
        }
        if settings.open && settings.mode == FleetMode::VisitAll {
            return Err(PlanError::InvalidParameter {
                name: "open",
                message:
                    "open tours apply to split mode only: in visit-all mode every robot's tour returns to its start"
                        .to_string(),
            });
        }
        let robots = match &starts {
            Starts::Given(s) => s.len(),
            Starts::Random(m) => *m,
        };
        if robots == 0 {
            return Err(PlanError::InvalidParameter {
                name: "robots",
                message: "a fleet needs at least one robot".to_string(),
            });
        }
        if robots.saturating_add(goals.len()) > MAX_GOALS {
            // starts and goals share one distance matrix
            return Err(PlanError::InvalidParameter {
                name: "robots",
                message: format!("{robots} robots and {} goals exceed the limit of {MAX_GOALS} starts and goals together (one distance matrix holds them all)", goals.len()),
            });
        }
        // a robot is a disk: its centre keeps the larger of clearance and radius from obstacles
        let widened = radius > model.clearance();
        let model = if widened { Arc::new(disk_model(&model, radius)?) } else { model };
        let for_robot = |err| if widened { too_close_for_robot(err, radius) } else { err };
        validate_goals(&model, &goals, 1).map_err(for_robot)?;
        let starts = match starts {
            Starts::Given(s) => {
                validate_starts(&model, &s, &goals, radius).map_err(for_robot)?;
                s
            }
            Starts::Random(m) => default_starts(&model, &goals, m, radius, settings.tour.seed)?,
        };
        Ok(Self { model, goals, starts, radius, settings, assigned: None })
    }

    /// An assigned fleet: every robot with its start and its own goals (mode `assigned`). The
    /// goals of all robots are checked together (distinct, free for the robot disk, mutually
    /// reachable), the starts as given starts are.
    ///
    /// # Errors
    /// As [`FleetProblem::new`]; a goal's index in errors counts through the robots in order.
    pub fn assigned(model: Arc<CollisionModel>, robots: &[RobotGoals], settings: FleetSettings) -> Result<Self> {
        let mut routes = Vec::with_capacity(robots.len());
        let mut goals = Vec::new();
        for r in robots {
            routes.push((goals.len()..goals.len() + r.goals.len()).collect());
            goals.extend_from_slice(&r.goals);
        }
        let starts = robots.iter().map(|r| r.start).collect();
        let settings = FleetSettings { mode: FleetMode::Assigned, ..settings };
        let mut problem = Self::new(model, goals, Starts::Given(starts), settings)?;
        problem.assigned = Some(routes);
        Ok(problem)
    }

    /// Each robot's goals (indices into [`FleetProblem::goals`]) in assigned mode.
    pub fn assigned_routes(&self) -> Option<&[Vec<usize>]> {
        self.assigned.as_deref()
    }

    /// The collision model of the robots' centres (clearance `max(clearance, radius)`).
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The goals, as given.
    pub fn goals(&self) -> &[Cell] {
        &self.goals
    }

    /// The starts, one per robot.
    pub fn starts(&self) -> &[Cell] {
        &self.starts
    }

    /// The robot radius in cells.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The settings.
    pub fn settings(&self) -> &FleetSettings {
        &self.settings
    }
}

/// A point too close to obstacles at the robot's clearance says that the robot's radius is
/// what does not fit (the user gave a radius, not that clearance).
fn too_close_for_robot(err: PlanError, radius: f64) -> PlanError {
    let widen = |problem| match problem {
        PointProblem::TooClose { .. } => PointProblem::TooCloseForRobot { radius },
        other => other,
    };
    match err {
        PlanError::InvalidGoal { index, cell, problem } => {
            PlanError::InvalidGoal { index, cell, problem: widen(problem) }
        }
        PlanError::InvalidPoint { role, cell, problem } => {
            PlanError::InvalidPoint { role, cell, problem: widen(problem) }
        }
        other => other,
    }
}

/// The collision model of a robot disk's centre: the clearance raised to the radius.
fn disk_model(model: &CollisionModel, radius: f64) -> Result<CollisionModel> {
    let grid = model.grid();
    let fits = radius <= grid.width().max(grid.height()) as f64;
    let built = if fits { CollisionModel::new(model.grid_arc().clone(), radius).ok() } else { None };
    built.ok_or_else(|| PlanError::InvalidParameter {
        name: "robot_radius",
        message: format!(
            "{radius:?} cells does not fit the {}x{} map (a robot keeps its radius from every obstacle and the map border)",
            grid.width(),
            grid.height()
        ),
    })
}

/// A point-to-point query between two valid cells.
#[derive(Debug, Clone)]
pub struct PointQuery {
    model: Arc<CollisionModel>,
    start: Cell,
    goal: Cell,
    settings: TourSettings,
}

impl PointQuery {
    /// Checks the settings and both points.
    ///
    /// # Errors
    /// [`PlanError::InvalidPoint`] naming `start` or `goal`, or an invalid setting.
    pub fn new(model: Arc<CollisionModel>, start: Cell, goal: Cell, settings: TourSettings) -> Result<Self> {
        settings.validate()?;
        validate_point(&model, "start", start)?;
        validate_point(&model, "goal", goal)?;
        Ok(Self { model, start, goal, settings })
    }

    /// The collision model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The shared handle of the collision model.
    pub fn model_arc(&self) -> &Arc<CollisionModel> {
        &self.model
    }

    /// Start and goal.
    pub fn ends(&self) -> (Cell, Cell) {
        (self.start, self.goal)
    }

    /// The settings.
    pub fn settings(&self) -> &TourSettings {
        &self.settings
    }
}

/// Many point-to-point queries on one model with one set of settings, every end checked.
#[derive(Debug, Clone)]
pub struct PointQueries {
    model: Arc<CollisionModel>,
    pairs: Vec<(Cell, Cell)>,
    settings: TourSettings,
}

/// What is wrong with a batch: the error [`PointQuery::new`] gives its first invalid pair, and
/// that pair's index (`None` for an invalid setting).
#[derive(Debug, Clone, PartialEq)]
pub struct QueryError {
    /// Index of the pair in the batch.
    pub index: Option<usize>,
    /// What is wrong with it.
    pub error: PlanError,
}

impl PointQueries {
    /// Checks the settings and both ends of every pair, in order.
    ///
    /// # Errors
    /// The first invalid setting, or the first pair with an invalid start or goal.
    pub fn new(
        model: Arc<CollisionModel>,
        pairs: Vec<(Cell, Cell)>,
        settings: TourSettings,
    ) -> std::result::Result<Self, Box<QueryError>> {
        settings.validate().map_err(|error| Box::new(QueryError { index: None, error }))?;
        for (index, &(start, goal)) in pairs.iter().enumerate() {
            validate_point(&model, "start", start)
                .and_then(|()| validate_point(&model, "goal", goal))
                .map_err(|error| Box::new(QueryError { index: Some(index), error }))?;
        }
        Ok(Self { model, pairs, settings })
    }

    /// The collision model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The pairs (start, goal), as given.
    pub fn pairs(&self) -> &[(Cell, Cell)] {
        &self.pairs
    }

    /// The settings.
    pub fn settings(&self) -> &TourSettings {
        &self.settings
    }
}
