//! Every user-facing option, defined once: its name (and how the Python API and the command
//! line spell it), its choices or range, its default and a one-line doc. The Python binding
//! exports [`OPTIONS`]; the API's defaults and the CLI's choices, defaults and help are built
//! from it, and a test checks that they agree.

use crate::error::{PlanError, Result};

/// One choice of a choice option.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Choice {
    /// The name users type.
    pub name: &'static str,
    /// What it means, in one line.
    pub doc: &'static str,
}

/// Generates a choice enum with `ALL`, `CHOICES`, `name()` and `parse()`; the first variant
/// listed is the default.
macro_rules! choice_enum {
    ($(#[$meta:meta])* $enum:ident, $option:literal, { $($(#[$vmeta:meta])* $variant:ident = $text:literal : $doc:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $enum {
            $($(#[$vmeta])* $variant),+
        }

        impl $enum {
            /// Every value, the default first.
            pub const ALL: &'static [Self] = &[$(Self::$variant),+];
            /// Names and docs of every value, the default first.
            pub const CHOICES: &'static [Choice] = &[$(Choice { name: $text, doc: $doc }),+];

            /// The name users type.
            pub fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $text),+
                }
            }

            /// Reads a name.
            ///
            /// # Errors
            /// [`PlanError::InvalidParameter`] naming the option and listing the choices.
            pub fn parse(text: &str) -> Result<Self> {
                match text {
                    $($text => Ok(Self::$variant),)+
                    _ => Err(unknown_choice($option, text, Self::CHOICES)),
                }
            }
        }

        impl Default for $enum {
            fn default() -> Self {
                Self::ALL[0]
            }
        }
    };
}

fn unknown_choice(option: &'static str, text: &str, choices: &[Choice]) -> PlanError {
    let names: Vec<&str> = choices.iter().map(|c| c.name).collect();
    let shown: String = text.chars().take(40).collect();
    let more = if text.chars().count() > 40 { "..." } else { "" };
    PlanError::InvalidParameter {
        name: option,
        message: format!("unknown value {shown:?}{more} (choose from {})", names.join(", ")),
    }
}

choice_enum!(
    /// How the visiting order of the goals is chosen.
    Order, "order", {
        /// The paper's genetic algorithm.
        Ga = "ga": "the paper's genetic algorithm",
        /// Nearest neighbour from goal 0.
        Nearest = "nearest": "nearest neighbour from goal 0",
        /// The order in which the goals were given.
        Given = "given": "the order in which the goals are given",
        /// Held-Karp: optimal, for small goal sets.
        Exact = "exact": "Held-Karp, optimal (up to exact_limit goals)",
        /// Greedy construction, 2-opt, Or-opt and kicks: the strongest heuristic.
        Best = "best": "iterated Lin-Kernighan: greedy construction, Lin-Kernighan and Or-opt moves, kicks; anytime (the strong heuristic)",
    }
);

choice_enum!(
    /// Which distances between goals the ordering minimises.
    Distance, "distance", {
        /// Straight lines, obstacles ignored (the paper).
        Euclidean = "euclidean": "straight lines, obstacles ignored (as in the paper)",
        /// Shortest 8-connected path lengths at the clearance.
        Geodesic = "geodesic": "shortest 8-connected path lengths at the clearance",
    }
);

choice_enum!(
    /// Which point-to-point planner connects consecutive goals.
    Planner, "planner", {
        /// The paper's Boundary Node Method.
        Bnm = "bnm": "the paper's Boundary Node Method",
        /// A* on the 8-connected grid (optimal on that graph).
        AStar = "astar": "A* on the 8-connected grid of free cell centres (optimal there)",
        /// Jump point search: A*'s optimal lengths, far fewer expansions (plain A* where the
        /// clearance makes the moves non-uniform, as at 0).
        Jps = "jps": "jump point search: A*'s optimal lengths, faster",
        /// Theta*: any-angle A* over free cell centres.
        Theta = "theta": "Theta*, any-angle A*",
        /// The exact Euclidean shortest path at the clearance (tangent visibility graph).
        Exact = "exact": "the true shortest path at the clearance (straight pieces and arcs)",
    }
);

choice_enum!(
    /// How planned paths are shortened afterwards.
    Enhance, "enhance", {
        /// The paper's Path Enhancement Method (greedy line-of-sight shortcutting).
        Pem = "pem": "the paper's Path Enhancement Method",
        /// The shortest path through the corridor of the initial path, bending at obstacle
        /// corners at the clearance.
        Taut = "taut": "the shortest path through the initial path's corridor",
        /// Keep the planner's path.
        None = "none": "keep the planner's path",
    }
);

choice_enum!(
    /// The potential of the Boundary Node Method.
    PotentialName, "potential", {
        /// `E = d_p + w * d_l` (the paper's text and Figure 2).
        Paper = "paper": "E = d_p + w * d_l (the paper's text and Figure 2)",
        /// `E = d_p`, the plain distance to the goal.
        Euclidean = "euclidean": "E = d_p, the distance to the goal",
        /// The printed Eq. 2-3, kept for comparison.
        Literal = "literal": "the printed Eq. 2-3 (has local minima in free space; for comparison)",
    }
);

choice_enum!(
    /// The planner that re-plans a segment the chosen planner could not plan.
    Fallback, "fallback", {
        /// A* (complete on the grid).
        AStar = "astar": "A* (complete on the grid)",
        /// Jump point search (complete on the grid, A*'s lengths).
        Jps = "jps": "jump point search (complete on the grid, A*'s lengths)",
        /// Theta*.
        Theta = "theta": "Theta*",
        /// No fallback: the segment stays failed.
        None = "none": "none: the segment stays failed",
    }
);

impl Fallback {
    /// The planner it stands for (`None` for no fallback).
    pub fn planner(self) -> Option<Planner> {
        match self {
            Self::AStar => Some(Planner::AStar),
            Self::Jps => Some(Planner::Jps),
            Self::Theta => Some(Planner::Theta),
            Self::None => None,
        }
    }
}

choice_enum!(
    /// How the goals are shared among the robots of a fleet.
    FleetMode, "mode", {
        /// Every robot visits every goal (the paper).
        VisitAll = "visit-all": "every robot visits every goal (the paper)",
        /// Every goal is visited by one robot.
        Split = "split": "the goals are shared out, each visited by one robot",
        /// Each robot has its own goals (a tasks file, or the agents of a MAPF scenario).
        Assigned = "assigned": "each robot visits its own goals (--tasks FILE or --scen FILE)",
    }
);

choice_enum!(
    /// How the robots of a fleet avoid each other.
    FleetMethod, "fleet_method", {
        /// Prioritised space-time planning with a complete fallback for groups in conflict.
        Planned = "planned": "space-time planning: every robot's timed path planned ahead, conflict-free",
        /// The paper's Section 5.2: each robot steps with its BNM, other robots' disks blocking
        /// boundary nodes at the same time step.
        Reactive = "reactive": "the paper's Section 5.2: robots step with the BNM and turn aside from each other",
    }
);

choice_enum!(
    /// What the allocation of split mode minimises.
    Objective, "objective", {
        /// The longest route; ties broken by the total length.
        Makespan = "makespan": "the longest route (ties: the total length)",
        /// The total length of all routes; ties broken by the longest route.
        Sum = "sum": "the total length of all routes (ties: the longest route)",
    }
);

/// The value of an option as a caller gives it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A name (choice options).
    Text(String),
    /// A number with a fraction (or any number for float options).
    Float(f64),
    /// A whole number, as given (it may be negative or huge: the range check tells).
    Int(i128),
    /// A flag.
    Bool(bool),
}

/// The range or choices of an option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// One of these names.
    Choice(&'static [Choice]),
    /// A finite number in `min..=max` (above `min` when `min_exclusive`).
    Float {
        /// Lower bound.
        min: f64,
        /// Whether `min` itself is refused.
        min_exclusive: bool,
        /// Upper bound.
        max: f64,
    },
    /// A whole number in `min..=max`.
    Int {
        /// Lower bound.
        min: u64,
        /// Upper bound.
        max: u64,
    },
    /// A flag.
    Bool,
}

/// The default of an option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultValue {
    /// A choice.
    Text(&'static str),
    /// A number.
    Float(f64),
    /// A whole number.
    Int(u64),
    /// A flag.
    Bool(bool),
    /// No value; the doc says what happens (for example, no time limit).
    Unset,
}

/// Which part of a plan an option belongs to (groups in the CLI help).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Goal ordering.
    Order,
    /// Segment planning and enhancement.
    Segment,
    /// Fleets.
    Fleet,
    /// The whole run (seed, clearance, time limit).
    Run,
}

impl Group {
    /// Its name in the exported table.
    pub fn name(self) -> &'static str {
        match self {
            Self::Order => "order",
            Self::Segment => "segment",
            Self::Fleet => "fleet",
            Self::Run => "run",
        }
    }
}

/// One option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptionSpec {
    /// The name in settings and plan files (`exact_time_limit_ms`).
    pub name: &'static str,
    /// The keyword of the Python API (`exact_time_limit_ms`; GA options are keys of `ga`).
    pub keyword: &'static str,
    /// The command-line flag (`--exact-time-ms`), empty when the CLI has none.
    pub flag: &'static str,
    /// Range or choices.
    pub kind: Kind,
    /// Default.
    pub default: DefaultValue,
    /// One line for docs and `--help`.
    pub doc: &'static str,
    /// Where it belongs.
    pub group: Group,
}

/// Default cap on the number of goals ordered exactly (2^14 x 14 table entries, about 2 MB
/// and a few milliseconds).
pub const DEFAULT_EXACT_LIMIT: usize = 15;

/// Largest cap accepted: at 25 goals the table already holds 2^24 x 24 entries (about 3.6 GB).
pub const MAX_EXACT_LIMIT: usize = 25;

/// Longest time budget of any option: one day, in milliseconds.
pub const MAX_TIME_MS: f64 = 86_400_000.0;

/// Most independent searches of one ordering (`best_runs`, the local search's `runs`).
pub const MAX_RUNS: usize = 64;

/// Largest clearance, robot radius or potential weight accepted, in cells.
pub const MAX_DISTANCE: f64 = 1e6;
/// Most robots of a fleet.
pub const MAX_ROBOTS: u64 = 1_000_000;

const fn float(min: f64, min_exclusive: bool, max: f64) -> Kind {
    Kind::Float { min, min_exclusive, max }
}

const fn spec(
    name: &'static str,
    keyword: &'static str,
    flag: &'static str,
    kind: Kind,
    default: DefaultValue,
    group: Group,
    doc: &'static str,
) -> OptionSpec {
    OptionSpec { name, keyword, flag, kind, default, doc, group }
}

use DefaultValue as D;

/// Every option, in the order the CLI help lists them.
pub const OPTIONS: &[OptionSpec] = &[
    spec("seed", "seed", "--seed", Kind::Int { min: 0, max: u64::MAX }, D::Int(0), Group::Run, "seed of every random choice; equal seeds give equal plans"),
    spec("clearance", "clearance", "--clearance", float(0.0, false, MAX_DISTANCE), D::Float(0.5), Group::Run, "cells every path keeps from obstacle squares and the map border (0.5: no corner cutting)"),
    spec("time_limit", "time_limit", "--time-limit", float(0.0, true, 1e9), D::Unset, Group::Run, "seconds the whole run may take; when reached it returns what it has: the best order so far, unplanned segments failed with reason time_limit (default: no limit)"),
    spec("order", "order", "--order", Kind::Choice(Order::CHOICES), D::Unset, Group::Order, "goal ordering (default: ga, the paper's; assigned fleets keep each robot's goals in the order given)"),
    spec("distance", "distance", "--distance", Kind::Choice(Distance::CHOICES), D::Unset, Group::Order, "what the ordering minimises (default: euclidean for one robot and visit-all, as in the paper; geodesic for split and assigned fleets, whose allocation must see the walls)"),
    spec("exact_limit", "exact_limit", "--exact-limit", Kind::Int { min: 0, max: MAX_EXACT_LIMIT as u64 }, D::Int(DEFAULT_EXACT_LIMIT as u64), Group::Order, "most goals order exact accepts (time and memory grow as 2^n)"),
    spec("best_time_limit_ms", "best_time_limit_ms", "--best-time-ms", float(0.0, true, MAX_TIME_MS), D::Float(1000.0), Group::Order, "time budget of order best, in ms"),
    spec("best_runs", "best_runs", "--best-runs", Kind::Int { min: 1, max: MAX_RUNS as u64 }, D::Int(2), Group::Order, "independent searches of order best, run at once on the cores, each with the whole budget; the shortest tour is kept (1: one core)"),
    spec("ga_population", "population", "", Kind::Int { min: 2, max: 100_000 }, D::Int(60), Group::Order, "GA: individuals per generation"),
    spec("ga_generations", "generations", "", Kind::Int { min: 0, max: 100_000_000 }, D::Int(0), Group::Order, "GA: most generations (0: max(600, 60 n))"),
    spec("ga_stall", "stall", "", Kind::Int { min: 0, max: 100_000_000 }, D::Int(0), Group::Order, "GA: stop after this many generations without improvement (0: max(150, 12 n))"),
    spec("ga_tournament", "tournament", "", Kind::Int { min: 1, max: 100_000 }, D::Int(3), Group::Order, "GA: tournament size of parent selection"),
    spec("ga_elitism", "elitism", "", Kind::Int { min: 0, max: 100_000 }, D::Int(2), Group::Order, "GA: individuals copied unchanged into the next generation"),
    spec("ga_crossover", "crossover", "", float(0.0, false, 1.0), D::Float(0.9), Group::Order, "GA: probability that two parents are recombined"),
    spec("ga_mutation", "mutation", "", float(0.0, false, 1.0), D::Float(0.4), Group::Order, "GA: probability that a child is mutated"),
    spec("planner", "planner", "--planner", Kind::Choice(Planner::CHOICES), D::Text("bnm"), Group::Segment, "segment planner"),
    spec("enhance", "enhance", "--enhance", Kind::Choice(Enhance::CHOICES), D::Text("pem"), Group::Segment, "path enhancement"),
    spec("potential", "potential", "--potential", Kind::Choice(PotentialName::CHOICES), D::Text("paper"), Group::Segment, "BNM potential"),
    spec("potential_weight", "potential_weight", "--potential-weight", float(0.0, false, MAX_DISTANCE), D::Float(0.5), Group::Segment, "w of the paper potential"),
    spec("fallback", "fallback", "--fallback", Kind::Choice(Fallback::CHOICES), D::Text("astar"), Group::Segment, "planner for segments the chosen planner cannot plan"),
    spec("exact_time_limit_ms", "exact_time_limit_ms", "--exact-time-ms", float(0.0, true, MAX_TIME_MS), D::Float(5000.0), Group::Segment, "time limit of one exact or taut query, in ms (a segment that hits it goes to the fallback)"),
    spec("robots", "robots", "--robots", Kind::Int { min: 1, max: MAX_ROBOTS }, D::Int(1), Group::Fleet, "number of robots; more than one plans a fleet"),
    spec("mode", "mode", "--mode", Kind::Choice(FleetMode::CHOICES), D::Text("visit-all"), Group::Fleet, "fleets: who visits which goal"),
    spec("fleet_method", "fleet_method", "--fleet-method", Kind::Choice(FleetMethod::CHOICES), D::Text("planned"), Group::Fleet, "fleets: how robots avoid each other"),
    spec("objective", "objective", "--objective", Kind::Choice(Objective::CHOICES), D::Text("makespan"), Group::Fleet, "split mode: what the allocation minimises"),
    spec("open", "open_tours", "--open", Kind::Bool, D::Bool(false), Group::Fleet, "split and assigned modes: routes end at their last goal, where the robot stays (the MAPF convention), instead of returning"),
    spec("robot_radius", "robot_radius", "--robot-radius", float(0.0, true, MAX_DISTANCE), D::Unset, Group::Fleet, "robot radius in cells (default: the clearance, 0.5 at clearance 0); robots keep twice it apart and max(clearance, radius) from obstacles"),
];

/// The option called `name`.
pub fn option(name: &str) -> Option<&'static OptionSpec> {
    OPTIONS.iter().find(|o| o.name == name)
}

impl OptionSpec {
    /// Checks `value` against the range or choices.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the option and its range.
    pub fn check(&self, value: &Value) -> Result<Value> {
        let bad = |message: String| PlanError::InvalidParameter { name: self.name, message };
        match (self.kind, value) {
            (Kind::Choice(choices), Value::Text(t)) => {
                if choices.iter().any(|c| c.name == t) {
                    Ok(value.clone())
                } else {
                    Err(unknown_choice(self.name, t, choices))
                }
            }
            (Kind::Choice(choices), other) => {
                let names: Vec<&str> = choices.iter().map(|c| c.name).collect();
                Err(bad(format!("{} (must be one of {})", shown(other), names.join(", "))))
            }
            (Kind::Float { min, min_exclusive, max }, Value::Float(_) | Value::Int(_)) => {
                let v = match value {
                    Value::Float(f) => *f,
                    Value::Int(i) => *i as f64,
                    _ => unreachable!(),
                };
                let low_ok = if min_exclusive { v > min } else { v >= min };
                if v.is_finite() && low_ok && v <= max {
                    Ok(Value::Float(v))
                } else {
                    let low = if min_exclusive { format!("above {min}") } else { format!("{min} or more") };
                    Err(bad(format!("{} (must be a finite number, {low}, at most {max})", shown(value))))
                }
            }
            (Kind::Int { min, max }, Value::Int(_) | Value::Float(_)) => {
                let whole = match value {
                    Value::Int(i) => Some(*i),
                    Value::Float(f) if f.is_finite() && f.fract() == 0.0 && f.abs() < 1e30 => Some(*f as i128),
                    _ => None,
                };
                match whole {
                    Some(i) if i >= i128::from(min) && i <= i128::from(max) => Ok(Value::Int(i)),
                    _ => Err(bad(format!("{} (must be a whole number from {min} to {max})", shown(value)))),
                }
            }
            (Kind::Bool, Value::Bool(_)) => Ok(value.clone()),
            (Kind::Float { .. } | Kind::Int { .. } | Kind::Bool, other) => {
                let what = match self.kind {
                    Kind::Bool => "true or false",
                    _ => "a number",
                };
                Err(bad(format!("{} (must be {what})", shown(other))))
            }
        }
    }
}

/// A value for a message, cut to a readable length.
fn shown(value: &Value) -> String {
    let text = match value {
        Value::Text(t) => format!("{t:?}"),
        Value::Float(f) => format!("{f:?}"),
        Value::Int(i) if i.unsigned_abs() < 10u128.pow(30) => i.to_string(),
        Value::Int(i) => format!("an integer of {} digits", i.unsigned_abs().to_string().len()),
        Value::Bool(b) => b.to_string(),
    };
    if text.chars().count() > 60 {
        format!("{}...", text.chars().take(60).collect::<String>())
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_every_default_is_in_range() {
        for (i, o) in OPTIONS.iter().enumerate() {
            assert!(
                OPTIONS[..i].iter().all(|p| p.name != o.name && (p.flag != o.flag || o.flag.is_empty())),
                "{}",
                o.name
            );
            let default = match o.default {
                D::Text(t) => Value::Text(t.to_string()),
                D::Float(f) => Value::Float(f),
                D::Int(i) => Value::Int(i128::from(i)),
                D::Bool(b) => Value::Bool(b),
                D::Unset => continue,
            };
            assert!(o.check(&default).is_ok(), "default of {}", o.name);
        }
    }

    #[test]
    fn choice_defaults_are_the_first_choice() {
        assert_eq!(option("planner").unwrap().default, D::Text(Planner::default().name()));
        assert_eq!(option("enhance").unwrap().default, D::Text(Enhance::default().name()));
        assert_eq!(option("fallback").unwrap().default, D::Text(Fallback::default().name()));
        assert_eq!(option("mode").unwrap().default, D::Text(FleetMode::default().name()));
        assert_eq!(Planner::parse("bnm"), Ok(Planner::Bnm));
        let err = Order::parse("fastest").unwrap_err().to_string();
        assert_eq!(err, "invalid order: unknown value \"fastest\" (choose from ga, nearest, given, exact, best)");
    }

    #[test]
    fn ranges_refuse_and_name_the_option() {
        let seed = option("seed").unwrap();
        assert_eq!(seed.check(&Value::Int(i128::from(u64::MAX))), Ok(Value::Int(i128::from(u64::MAX))));
        assert!(seed.check(&Value::Int(-1)).unwrap_err().to_string().contains("invalid seed: -1"));
        assert!(seed.check(&Value::Float(1.5)).is_err());
        assert_eq!(seed.check(&Value::Float(3.0)), Ok(Value::Int(3)));
        let c = option("clearance").unwrap();
        assert!(c.check(&Value::Float(f64::NAN)).is_err());
        assert!(c.check(&Value::Bool(true)).is_err());
        assert_eq!(c.check(&Value::Int(0)), Ok(Value::Float(0.0)));
        assert!(option("robot_radius").unwrap().check(&Value::Float(0.0)).is_err());
        assert!(option("open").unwrap().check(&Value::Int(1)).is_err());
    }
}
