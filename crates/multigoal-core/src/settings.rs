//! Settings of every stage, in one leaf module that every stage may read: the values the
//! options table ([`crate::options`]) describes, after parsing and range checks.

use crate::error::{PlanError, Result};
use crate::options::{
    option, Distance, Enhance, Fallback, FleetMethod, FleetMode, Objective, Order, Planner, PotentialName, Value,
    OPTIONS,
};
pub use crate::options::{DEFAULT_EXACT_LIMIT, MAX_EXACT_LIMIT, MAX_RUNS};

/// Parameters of the genetic algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaSettings {
    /// Individuals per generation.
    pub population: usize,
    /// Upper bound on generations (0: `max(600, 60 n)`).
    pub generations: usize,
    /// Stop after this many generations without improvement (0: `max(150, 12 n)`).
    pub stall: usize,
    /// Tournament size of parent selection.
    pub tournament: usize,
    /// Individuals copied unchanged into the next generation.
    pub elitism: usize,
    /// Probability that two parents are recombined (else the first is copied).
    pub crossover_rate: f64,
    /// Probability that a child is mutated.
    pub mutation_rate: f64,
}

impl Default for GaSettings {
    /// Defaults that reach the brute-force optimum on small instances in well under a
    /// millisecond (see the tests and the benchmarks).
    fn default() -> Self {
        Self {
            population: 60,
            generations: 0,
            stall: 0,
            tournament: 3,
            elitism: 2,
            crossover_rate: 0.9,
            mutation_rate: 0.4,
        }
    }
}

impl GaSettings {
    /// The generation budget and stall limit for `n` goals: a permutation space that grows
    /// with n needs more generations for the same quality.
    pub fn budget(&self, n: usize) -> (usize, usize) {
        let generations = if self.generations == 0 { (60 * n).max(600) } else { self.generations };
        let stall = if self.stall == 0 { (12 * n).max(150) } else { self.stall };
        (generations, stall)
    }
}

impl GaSettings {
    /// Checks the ranges.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a population under 2, a tournament of 0, an elitism
    /// not below the population, or a rate outside [0, 1].
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, message: String| Err(PlanError::InvalidParameter { name, message });
        if self.population < 2 || self.population > 100_000 {
            return bad("ga_population", format!("{} (must be 2 to 100000)", self.population));
        }
        if self.tournament == 0 || self.tournament > self.population {
            return bad("ga_tournament", format!("{} (must be 1 to the population)", self.tournament));
        }
        if self.elitism >= self.population {
            return bad("ga_elitism", format!("{} (must be below the population)", self.elitism));
        }
        for (name, v) in [("ga_crossover", self.crossover_rate), ("ga_mutation", self.mutation_rate)] {
            if !(0.0..=1.0).contains(&v) {
                return bad(name, format!("{v} (must be a probability in [0, 1])"));
            }
        }
        Ok(())
    }
}

/// Parameters of [`improve_tour`](crate::order::local_search::improve_tour).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSearchSettings {
    /// Wall-time budget in milliseconds (a safety cap when `max_kicks` is set).
    pub time_limit_ms: f64,
    /// After this many kicks in a row that do not shorten the tour, or after
    /// `stall_kicks_per_goal` times the number of goals where that is more (see
    /// [`LocalSearchSettings::stall_limit`]), the search restarts from a perturbed tour (at
    /// most `idle_restarts` times in a row without gain below 500 goals, then it stops; from
    /// 500 goals until `max_kicks` or the time limit).
    pub max_stall_kicks: usize,
    /// Kicks in a row without improvement allowed per goal.
    pub stall_kicks_per_goal: usize,
    /// Below 500 goals: how many times a stalled search restarts from a perturbed tour in a
    /// row without finding a shorter one before it stops (0: it stops at the first stall).
    /// From 500 goals the search restarts until `max_kicks` or the time limit.
    pub idle_restarts: usize,
    /// Record-to-record walk of a stalled search: once the moves have widened and still no
    /// kick shortens the tour, a kick that leaves it at most this many mean edge lengths (of
    /// the best tour) longer than the best is kept with probability 1/2, so that the search can
    /// cross the ridge around the basin it settled in (the best tour stays saved). 0 keeps
    /// only kicks that do not lengthen the tour.
    pub walk_deviation: f64,
    /// Stop after this many kicks in all; set it (with a generous time limit) for results
    /// that do not depend on the speed of the machine.
    pub max_kicks: Option<usize>,
    /// Candidate list size: moves are only tried towards this many nearest goals.
    pub neighbours: usize,
    /// Independent searches from the same construction, each with its own kicks (the first
    /// with `seed`), run on the threads of the pool at once and each with the whole budget;
    /// the shortest tour is kept. With one thread they run one after the other: where the
    /// budget binds, the later ones find it spent and the answer is that of the first; an
    /// instance that settles first takes the time of all of them. `max_kicks` counts per
    /// search. The search on sparse distances (large goal sets on a map), which learns
    /// distances as it goes, runs once.
    pub runs: usize,
    /// Seed of the kicks.
    pub seed: u64,
}

impl Default for LocalSearchSettings {
    /// One second at most, and 1000 kicks without improvement or 10 per goal, whichever is
    /// more: enough to settle instances of a few hundred goals (see the TSPLIB measurement in
    /// the tests), while thousands of goals use the whole budget.
    fn default() -> Self {
        Self {
            time_limit_ms: 1000.0,
            max_stall_kicks: 1_000,
            stall_kicks_per_goal: 10,
            idle_restarts: 3,
            walk_deviation: 1.0,
            max_kicks: None,
            neighbours: 10,
            runs: 2,
            seed: 0,
        }
    }
}

impl LocalSearchSettings {
    /// Kicks in a row without improvement after which a run over `n` goals stops.
    #[must_use]
    pub fn stall_limit(&self, n: usize) -> usize {
        self.max_stall_kicks.max(self.stall_kicks_per_goal.saturating_mul(n))
    }

    /// Checks the ranges.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a time limit that is not a positive finite number
    /// of milliseconds, a candidate list size outside 1..=1000, runs outside 1..=64, or a walk
    /// deviation that is not a finite number of at least 0.
    pub fn validate(&self) -> Result<()> {
        if !(self.walk_deviation.is_finite() && self.walk_deviation >= 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "walk_deviation",
                message: format!(
                    "{:?} (must be a finite number of mean edge lengths, at least 0)",
                    self.walk_deviation
                ),
            });
        }
        if !(self.time_limit_ms.is_finite() && self.time_limit_ms > 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "time_limit_ms",
                message: format!("{:?} (must be a positive number of milliseconds)", self.time_limit_ms),
            });
        }
        if self.neighbours == 0 || self.neighbours > 1000 {
            return Err(PlanError::InvalidParameter {
                name: "neighbours",
                message: format!("{} (must be 1 to 1000)", self.neighbours),
            });
        }
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(PlanError::InvalidParameter {
                name: "runs",
                message: format!("{} (must be 1 to {MAX_RUNS})", self.runs),
            });
        }
        Ok(())
    }
}

/// Settings of the exact planner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactSettings {
    /// Give up (status `timeout`) after this many milliseconds.
    pub time_limit_ms: f64,
    /// Largest turn (radians) of one polyline piece when arcs are drawn.
    pub arc_step: f64,
}

impl Default for ExactSettings {
    fn default() -> Self {
        Self { time_limit_ms: 5000.0, arc_step: 10f64.to_radians() }
    }
}

/// Which potential function to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PotentialKind {
    /// `E = d_p + w * d_l`: zero at g2, growing away from it, pulling back toward the g1-g2
    /// line after a detour (the behaviour the paper's text and Figure 2 describe).
    Paper {
        /// Weight of the line distance (default 0.5).
        weight: f64,
    },
    /// The closest reading of the printed Eq. 2-3, `E = sqrt((s / D)^2 + d_l^2)` with
    /// `s = sqrt(max(0, d_p^2 - d_l^2))`. For comparison only: on the 8-connected grid it has
    /// local minima in free space wherever the g1-g2 line is not a grid direction.
    Literal,
    /// `E = d_p`, the plain distance to the goal.
    Euclidean,
}

impl PotentialKind {
    /// The default: [`PotentialKind::Paper`] with weight 0.5.
    pub const DEFAULT: Self = Self::Paper { weight: 0.5 };

    /// The user-facing name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper { .. } => "paper",
            Self::Literal => "literal",
            Self::Euclidean => "euclidean",
        }
    }
}

impl PotentialKind {
    /// The potential called `name` with the paper weight `weight`.
    pub fn from_name(name: PotentialName, weight: f64) -> Self {
        match name {
            PotentialName::Paper => Self::Paper { weight },
            PotentialName::Euclidean => Self::Euclidean,
            PotentialName::Literal => Self::Literal,
        }
    }
}

/// Budgets of the fleet planner. The fields are floors (small maps keep the budgets they
/// always had); the budgets of a search derive from the map (free cells of the collision
/// model), the leg (its length) and the robots in the way, and every search also answers to
/// the run's [`crate::termination::Termination`]: a leg search that runs out is repeated with
/// twice the budget, up to [`FleetBudget::leg_cap`], while time remains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetBudget {
    /// Least expansions of the first search of a leg on the whole grid.
    pub leg_expansions: usize,
    /// Least expansions of a guided leg search before the grid search takes over.
    pub guide_expansions: usize,
    /// Priority orders tried (each attempt re-plans the whole fleet; fewer when time is up).
    pub attempts: usize,
    /// Joint searches of the fallback per robot left unplanned.
    pub joint_searches: usize,
    /// Least expansions of one joint search.
    pub joint_expansions: usize,
    /// Whether a closed tour may be run the other way round when that resolves a conflict:
    /// off where the order is a promise of its own (`given`, `nearest`); a reversed tour of a
    /// cost-based order (GA, best, exact) costs the same on symmetric distances.
    pub reorder: bool,
}

/// Expansions of a first leg search per cell of the leg's octile length and per robot
/// sharing the map: an unobstructed A* expands a band around its path; every other robot may
/// force a detour or a wait that re-expands about as much again.
pub const LEG_EXPANSIONS_PER_CELL: usize = 64;

/// Times each free cell may be expanded by a leg search at its cap, per robot sharing the
/// map: a cell is expanded once per safe interval, and each other robot passing it (to a goal
/// and back) splits its time into at most two more. The cap is free cells x this x robots: a
/// horizon of the whole map's space-time that a solvable leg needs at most.
pub const LEG_INTERVALS_PER_ROBOT: usize = 2;

/// Expansions of a guided leg search per cell of its guide: along a path a search moves
/// forward, back or waits; eight visits per cell leave room for the waits of several robots.
pub const GUIDE_EXPANSIONS_PER_CELL: usize = 8;

/// Expansions of a joint search per free cell and per robot of the group: a joint search that
/// resolves a local deadlock searches near the robots' routes; one that needs the whole
/// product space is cut by this (and by the time limit).
pub const JOINT_EXPANSIONS_PER_CELL: usize = 64;

/// Most expansions of one joint search: its nodes (about 100 bytes each, with the queue) stay
/// within a few hundred megabytes on any map.
pub const JOINT_EXPANSIONS_CAP: usize = 1_000_000;

impl FleetBudget {
    /// The first budget of a grid search for a leg of octile length `leg` on a map of
    /// `free` free cells shared by `robots` robots (never above [`FleetBudget::leg_cap`]).
    pub fn leg_first(&self, free: usize, leg: f64, robots: usize) -> usize {
        let by_leg =
            (leg.max(1.0).ceil() as usize).saturating_mul(LEG_EXPANSIONS_PER_CELL).saturating_mul(robots.max(1));
        by_leg.max(self.leg_expansions).min(self.leg_cap(free, robots))
    }

    /// The largest budget of a grid leg search (see [`LEG_INTERVALS_PER_ROBOT`]).
    pub fn leg_cap(&self, free: usize, robots: usize) -> usize {
        free.saturating_mul(LEG_INTERVALS_PER_ROBOT).saturating_mul(robots.max(1)).max(self.leg_expansions)
    }

    /// The budget of a guided leg search along a guide of `cells` cells.
    pub fn guide(&self, cells: usize) -> usize {
        cells.saturating_mul(GUIDE_EXPANSIONS_PER_CELL).max(self.guide_expansions)
    }

    /// The budget of a joint search for `k` robots on a map of `free` free cells.
    pub fn joint(&self, free: usize, k: usize) -> usize {
        free.saturating_mul(JOINT_EXPANSIONS_PER_CELL)
            .saturating_mul(k)
            .clamp(self.joint_expansions, JOINT_EXPANSIONS_CAP.max(self.joint_expansions))
    }
}

impl Default for FleetBudget {
    fn default() -> Self {
        Self {
            leg_expansions: 30_000,
            guide_expansions: 2_000,
            attempts: 6,
            joint_searches: 4,
            joint_expansions: 20_000,
            reorder: true,
        }
    }
}

/// Settings of a single-robot tour (and the tour part of a fleet).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TourSettings {
    /// Goal ordering.
    pub order: Order,
    /// Distances the ordering works on.
    pub distance: Distance,
    /// Segment planner.
    pub planner: Planner,
    /// Path enhancement.
    pub enhance: Enhance,
    /// Potential of the BNM.
    pub potential: PotentialKind,
    /// Planner that re-plans a failed segment (`None`: the segment stays failed).
    pub fallback: Option<Planner>,
    /// Genetic algorithm parameters (for [`Order::Ga`]).
    pub ga: GaSettings,
    /// Settings of the exact planner (and of taut enhancement).
    pub exact: ExactSettings,
    /// Largest number of goals `exact` ordering accepts.
    pub exact_order_limit: usize,
    /// Budget of the `best` ordering (its seed is replaced by `seed`).
    pub local_search: LocalSearchSettings,
    /// Seed of every random choice.
    pub seed: u64,
    /// Seconds the whole run may take (`None`: no limit).
    pub time_limit: Option<f64>,
}

impl Default for TourSettings {
    /// The paper's pipeline: GA ordering, BNM, PEM, A* fallback.
    fn default() -> Self {
        Self {
            order: Order::Ga,
            distance: Distance::Euclidean,
            planner: Planner::Bnm,
            enhance: Enhance::Pem,
            potential: PotentialKind::DEFAULT,
            fallback: Some(Planner::AStar),
            ga: GaSettings::default(),
            exact: ExactSettings::default(),
            exact_order_limit: DEFAULT_EXACT_LIMIT,
            local_search: LocalSearchSettings::default(),
            seed: 0,
            time_limit: None,
        }
    }
}

/// Settings of a fleet plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetSettings {
    /// Mode.
    pub mode: FleetMode,
    /// Allocation objective (split).
    pub objective: Objective,
    /// Open tours end at the last goal instead of returning to the start.
    pub open: bool,
    /// How robots avoid each other.
    pub method: FleetMethod,
    /// Robot radius in cells (`None`: the clearance, or [`DEFAULT_RADIUS_AT_ZERO_CLEARANCE`]).
    pub radius: Option<f64>,
    /// Ordering, segment planner (the guide paths of visit-all), enhancement, seed.
    pub tour: TourSettings,
    /// Search budgets.
    pub budget: FleetBudget,
}

impl Default for FleetSettings {
    fn default() -> Self {
        Self {
            mode: FleetMode::VisitAll,
            objective: Objective::Makespan,
            open: false,
            method: FleetMethod::Planned,
            radius: None,
            tour: TourSettings::default(),
            budget: FleetBudget::default(),
        }
    }
}

/// The robot radius of a fleet planned at clearance 0 when none is given: robots then occupy
/// their own cell (a radius of 0 would let robots pass through each other).
pub const DEFAULT_RADIUS_AT_ZERO_CLEARANCE: f64 = 0.5;

impl FleetSettings {
    /// The robot radius at `clearance`: the given one, else the clearance, else
    /// [`DEFAULT_RADIUS_AT_ZERO_CLEARANCE`].
    pub fn radius_at(&self, clearance: f64) -> f64 {
        self.radius.unwrap_or(if clearance > 0.0 { clearance } else { DEFAULT_RADIUS_AT_ZERO_CLEARANCE })
    }
}

fn text(v: &Value) -> &str {
    match v {
        Value::Text(t) => t,
        _ => "",
    }
}

fn float(v: &Value) -> f64 {
    match v {
        Value::Float(f) => *f,
        Value::Int(i) => *i as f64,
        _ => f64::NAN,
    }
}

fn whole(v: &Value) -> u64 {
    match v {
        Value::Int(i) => u64::try_from(*i).unwrap_or(u64::MAX),
        _ => 0,
    }
}

/// `pairs` in the order of [`crate::options::OPTIONS`], so that a result never depends on the
/// order the caller listed them in (`potential` is set before `potential_weight`).
fn in_table_order(pairs: &[(String, Value)]) -> Vec<&(String, Value)> {
    let rank = |name: &str| OPTIONS.iter().position(|o| o.name == name).unwrap_or(usize::MAX);
    let mut sorted: Vec<&(String, Value)> = pairs.iter().collect();
    sorted.sort_by_key(|(name, _)| rank(name));
    sorted
}

impl TourSettings {
    /// The default settings with `pairs` (option name, value) applied.
    ///
    /// # Errors
    /// As [`TourSettings::set`].
    pub fn from_options(pairs: &[(String, Value)]) -> Result<Self> {
        let mut settings = Self::default();
        for (name, value) in in_table_order(pairs) {
            // options of other parts (fleet options, the clearance of the model) are checked
            // here too, and belong to the caller
            if !settings.set(name, value)? {
                if let Some(spec) = option(name) {
                    spec.check(value)?;
                }
            }
        }
        Ok(settings)
    }

    /// Sets the option `name` (as in [`crate::options::OPTIONS`]) after checking `value`.
    /// Returns `false` for a valid option that is not a tour setting (fleet options, `clearance`).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an unknown option or a value out of its range.
    pub fn set(&mut self, name: &str, value: &Value) -> Result<bool> {
        let Some(spec) = option(name) else {
            return Err(PlanError::InvalidParameter {
                name: "settings",
                message: format!("unknown option {:?}", name.chars().take(40).collect::<String>()),
            });
        };
        let v = spec.check(value)?;
        match name {
            "order" => self.order = Order::parse(text(&v))?,
            "distance" => self.distance = Distance::parse(text(&v))?,
            "planner" => self.planner = Planner::parse(text(&v))?,
            "enhance" => self.enhance = Enhance::parse(text(&v))?,
            "fallback" => self.fallback = Fallback::parse(text(&v))?.planner(),
            "potential" => {
                let weight = match self.potential {
                    PotentialKind::Paper { weight } => weight,
                    _ => 0.5,
                };
                self.potential = PotentialKind::from_name(PotentialName::parse(text(&v))?, weight);
            }
            "potential_weight" => {
                if let PotentialKind::Paper { weight } = &mut self.potential {
                    *weight = float(&v);
                }
            }
            "exact_time_limit_ms" => self.exact.time_limit_ms = float(&v),
            "best_time_limit_ms" => self.local_search.time_limit_ms = float(&v),
            "best_runs" => self.local_search.runs = whole(&v) as usize,
            "exact_limit" => self.exact_order_limit = whole(&v) as usize,
            "seed" => self.seed = whole(&v),
            "time_limit" => self.time_limit = Some(float(&v)),
            "ga_population" => self.ga.population = whole(&v) as usize,
            "ga_generations" => self.ga.generations = whole(&v) as usize,
            "ga_stall" => self.ga.stall = whole(&v) as usize,
            "ga_tournament" => self.ga.tournament = whole(&v) as usize,
            "ga_elitism" => self.ga.elitism = whole(&v) as usize,
            "ga_crossover" => self.ga.crossover_rate = float(&v),
            "ga_mutation" => self.ga.mutation_rate = float(&v),
            _ => return Ok(false),
        }
        Ok(true)
    }
}

impl FleetSettings {
    /// The default settings with `pairs` (option name, value) applied.
    ///
    /// # Errors
    /// As [`TourSettings::set`].
    pub fn from_options(pairs: &[(String, Value)]) -> Result<Self> {
        let mut settings = Self::default();
        for (name, value) in in_table_order(pairs) {
            if settings.tour.set(name, value)? {
                continue;
            }
            let v = option(name).map(|o| o.check(value)).transpose()?;
            match (name.as_str(), v) {
                ("mode", Some(v)) => settings.mode = FleetMode::parse(text(&v))?,
                ("fleet_method", Some(v)) => settings.method = FleetMethod::parse(text(&v))?,
                ("objective", Some(v)) => settings.objective = Objective::parse(text(&v))?,
                ("open", Some(Value::Bool(b))) => settings.open = b,
                ("robot_radius", Some(v)) => settings.radius = Some(float(&v)),
                _ => {}
            }
        }
        // allocation must see the walls: split and assigned fleets order on geodesic distances
        // unless told otherwise (one robot and visit-all keep the paper's straight lines)
        let given = |option: &str| pairs.iter().any(|(name, _)| name == option);
        if settings.mode != FleetMode::VisitAll && !given("distance") {
            settings.tour.distance = Distance::Geodesic;
        }
        // an assigned robot visits its goals in the order given unless an ordering is asked for
        if settings.mode == FleetMode::Assigned && !given("order") {
            settings.tour.order = Order::Given;
        }
        Ok(settings)
    }
}

impl TourSettings {
    /// Checks the ranges of every part (options parsed by [`TourSettings::set`] are already in
    /// range; settings built in code are checked here).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first setting out of range.
    pub fn validate(&self) -> Result<()> {
        self.ga.validate()?;
        self.local_search.validate()?;
        if !(self.exact.time_limit_ms.is_finite() && self.exact.time_limit_ms > 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "exact_time_limit_ms",
                message: format!("{:?} (must be a positive number of milliseconds)", self.exact.time_limit_ms),
            });
        }
        if let PotentialKind::Paper { weight } = self.potential {
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(PlanError::InvalidParameter {
                    name: "potential_weight",
                    message: format!("{weight} (must be finite and >= 0)"),
                });
            }
        }
        if let Some(t) = self.time_limit {
            if t.is_nan() || t <= 0.0 {
                return Err(PlanError::InvalidParameter {
                    name: "time_limit",
                    message: format!("{t:?} (must be a positive number of seconds)"),
                });
            }
        }
        Ok(())
    }
}
