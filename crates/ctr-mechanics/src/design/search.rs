//! The search: a global derivative-free optimiser over the continuous design variables of
//! each stock set ([`DesignSpace`]), with the stock choice as a discrete outer loop.
//!
//! **Optimiser.** Differential evolution (Storn & Price 1997; DE/best/1/exp, F = 0.6,
//! CR = 0.9) from the `metaheuristics-nature` crate. Chosen over CMA-ES because the score is
//! a lexicographic, piecewise-constant-in-places comparison (feasibility first) that DE's
//! one-to-one selection uses as it is, without ranks or a step-size model; because the crate
//! evaluates a generation in parallel with rayon from per-individual random streams, so a
//! seed gives the same result on any number of threads (the `cmaes` crate's seeded runs are
//! reproducible only with its serial update, and it brings a second nalgebra); and because it
//! handles the variables' bounds itself.
//!
//! **Stock.** Every nesting stock set ([`DesignTask::stock_sets`]) is screened by a short run
//! (`screening` generations); the best set's population then continues for the remaining
//! `generations`. With one set, it alone runs.
//!
//! **Stopping.** After the generation limit, or once the best design is feasible and its
//! margin has not grown by [`MARGIN_PROGRESS`] for `stall` generations.
//!
//! **Warm starts.** Each target's inverse kinematics starts from the actuation the best
//! design so far used for it, updated between generations only, so that results do not
//! depend on the order in which a generation is evaluated.

use std::sync::RwLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use metaheuristics_nature::pareto::Best;
use metaheuristics_nature::{Bounded, Ctx, De, ObjFunc, Pool, Solver, WithProduct};

use super::{DesignSpace, DesignTask, Evaluation, EvaluationOptions, Score, evaluate};
use crate::{Actuation, MechanicsError};

/// Margin growth below which a feasible search counts a generation as stalled.
pub const MARGIN_PROGRESS: f64 = 1e-3;

/// Effort and seed of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Seed of the whole search (same seed, same design).
    pub seed: u64,
    /// Designs per generation.
    pub population: usize,
    /// Generations of the screening run of each stock set (several sets only).
    pub screening: usize,
    /// Most generations of the main run.
    pub generations: usize,
    /// Feasible generations without margin progress after which the search stops.
    pub stall: usize,
    /// One evaluation's effort.
    pub evaluation: EvaluationOptions,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            seed: 1,
            population: 24,
            screening: 6,
            generations: 60,
            stall: 8,
            evaluation: EvaluationOptions::default(),
        }
    }
}

impl SearchOptions {
    /// The most evaluations a search of `sets` stock sets makes.
    pub fn budget(&self, sets: usize) -> usize {
        let screening = if sets > 1 {
            sets * (self.screening + 1)
        } else {
            0
        };
        self.population * (screening + self.generations + 1)
    }

    /// The search of `population` designs per generation for at most `generations`
    /// generations from `seed` (`ctr design --seed --population --generations`); each stock
    /// set is screened for a sixth of the main run, at least 2 generations.
    ///
    /// ```
    /// use ctr_mechanics::design::SearchOptions;
    /// let options = SearchOptions::with_effort(7, 12, 60);
    /// assert_eq!((options.seed, options.population, options.generations), (7, 12, 60));
    /// assert_eq!(options.screening, 10);
    /// assert_eq!(SearchOptions::with_effort(1, 12, 6).screening, 2);
    /// ```
    pub fn with_effort(seed: u64, population: usize, generations: usize) -> Self {
        Self {
            seed,
            population,
            screening: generations.div_ceil(6).max(2),
            generations,
            ..Self::default()
        }
    }
}

/// What the search reports as it goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Designs evaluated so far.
    pub evaluations: usize,
    /// The most it will evaluate.
    pub budget: usize,
}

/// The search's result: the best design evaluated.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// The best design's evaluation.
    pub best: Evaluation,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Generations run (screening included).
    pub generations: usize,
}

/// A score with the evaluation it came from (`None`: the design could not be built).
type Fit = WithProduct<Score, Option<Evaluation>>;

/// The objective of one stock set.
struct Objective<'a> {
    space: DesignSpace<'a>,
    task: &'a DesignTask,
    options: EvaluationOptions,
    starts: RwLock<Vec<Actuation>>,
    evaluations: &'a AtomicUsize,
    budget: usize,
    progress: &'a (dyn Fn(&Progress) + Sync),
}

impl Bounded for Objective<'_> {
    fn bound(&self) -> &[[f64; 2]] {
        self.space.bounds()
    }
}

impl ObjFunc for Objective<'_> {
    type Ys = Fit;

    fn fitness(&self, xs: &[f64]) -> Fit {
        let starts = self.starts.read().map(|s| s.clone()).unwrap_or_default();
        let evaluation = match self.space.robot(xs) {
            Ok((robot, shortfall)) => evaluate(
                self.task,
                robot,
                self.space.sizes(),
                shortfall,
                &starts,
                &self.options,
            ),
            // Not expected with validated stock and bounds; ranked last if it happens.
            Err(_) => {
                let worst = Score {
                    constraints: f64::INFINITY,
                    reach: f64::INFINITY,
                    margin: f64::NEG_INFINITY,
                };
                return WithProduct::new(worst, None);
            }
        };
        let done = self.evaluations.fetch_add(1, Ordering::Relaxed) + 1;
        (self.progress)(&Progress {
            evaluations: done,
            budget: self.budget,
        });
        WithProduct::new(evaluation.score, Some(evaluation))
    }
}

/// One run of DE over one stock set, from `pool` (or a uniform random population).
struct Run {
    pool: Vec<Vec<f64>>,
    pool_y: Vec<Fit>,
    best: Fit,
    best_xs: Vec<f64>,
    generations: usize,
}

fn run(
    objective: Objective<'_>,
    options: &SearchOptions,
    seed: u64,
    generations: usize,
    pool: Option<(Vec<Vec<f64>>, Vec<Fit>)>,
) -> Run {
    let mut snapshot: Option<(Vec<Vec<f64>>, Vec<Fit>)> = None;
    let mut best_margin = f64::NEG_INFINITY;
    let mut stalled = 0;
    let mut ran = 0;
    let stall = options.stall.max(1);
    let builder = Solver::build(De::default(), objective)
        .seed(seed)
        .pop_num(options.population.max(4))
        .task(move |ctx: &Ctx<Objective<'_>>| {
            let score = ctx.best.as_result_fit().ys();
            if score.feasible() {
                if score.margin > best_margin + MARGIN_PROGRESS {
                    best_margin = score.margin;
                    stalled = 0;
                } else {
                    stalled += 1;
                }
            }
            ctx.r#gen as usize >= generations || stalled >= stall
        })
        .callback(|ctx: &Ctx<Objective<'_>>| {
            ran = ctx.r#gen as usize;
            let best = ctx.best.as_result_fit();
            if let Some(evaluation) = best.as_result() {
                let starts: Vec<Actuation> =
                    evaluation.targets.iter().map(|t| t.actuation).collect();
                if let Ok(mut shared) = ctx.func.starts.write() {
                    *shared = starts;
                }
            }
            snapshot = Some((ctx.pool.clone(), ctx.pool_y.clone()));
        });
    let builder = match pool {
        Some((pool, pool_y)) => builder.init_pool(Pool::Ready { pool, pool_y }),
        None => builder,
    };
    let solver = builder.solve();
    let best = solver.as_best_fit().clone();
    let best_xs = solver.as_best_xs().to_vec();
    let (pool, pool_y) = snapshot.unwrap_or_default();
    Run {
        pool,
        pool_y,
        best,
        best_xs,
        generations: ran,
    }
}

/// Searches `task` for the best design (module docs); `progress` is called after every
/// evaluation, from any thread. The error is that of a design that could not be built,
/// which validated tasks do not produce.
pub fn search(
    task: &DesignTask,
    options: &SearchOptions,
    progress: &(dyn Fn(&Progress) + Sync),
) -> Result<SearchResult, MechanicsError> {
    let sets = task.stock_sets();
    let budget = options.budget(sets.len());
    let evaluations = AtomicUsize::new(0);
    let objective = |sizes: &[usize]| Objective {
        space: DesignSpace::new(task, sizes),
        task,
        options: options.evaluation,
        starts: RwLock::new(Vec::new()),
        evaluations: &evaluations,
        budget,
        progress,
    };
    let seed_of = |set: usize, round: u64| {
        options.seed ^ (set as u64 + 1).wrapping_mul(0xA076_1D64_78BD_642F) ^ round
    };
    let mut generations = 0;
    let (chosen, pool) = if sets.len() > 1 {
        let mut screened: Option<(usize, Run)> = None;
        for (k, sizes) in sets.iter().enumerate() {
            let r = run(
                objective(sizes),
                options,
                seed_of(k, 0),
                options.screening,
                None,
            );
            generations += r.generations;
            let better = screened
                .as_ref()
                .is_none_or(|(_, b)| r.best.ys() < b.best.ys());
            if better {
                screened = Some((k, r));
            }
        }
        match screened {
            Some((k, r)) => (k, Some((r.pool, r.pool_y))),
            None => (0, None),
        }
    } else {
        (0, None)
    };
    let sizes = sets.get(chosen).cloned().unwrap_or_default();
    let main = run(
        objective(&sizes),
        options,
        seed_of(chosen, 1),
        options.generations,
        pool.filter(|(p, _)| p.len() == options.population.max(4)),
    );
    generations += main.generations;
    let best = match main.best.as_result() {
        Some(best) => best.clone(),
        None => {
            let (robot, shortfall) = DesignSpace::new(task, &sizes).robot(&main.best_xs)?;
            evaluate(task, robot, &sizes, shortfall, &[], &options.evaluation)
        }
    };
    Ok(SearchResult {
        best,
        evaluations: evaluations.load(Ordering::Relaxed),
        generations,
    })
}
