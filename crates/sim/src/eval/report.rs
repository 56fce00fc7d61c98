//! Scoring a run and tallying a suite: per encounter the metrics and the verdict, per case
//! success and score, per family and over the suite the rates a table shows.

use aeolus_colreg::{
    PairMetrics, RouteMetrics, ScoreParams, Situation, Track, Verdict, judge, pair_metrics,
    route_metrics,
};
use serde::Serialize;

use super::run::{CaseRun, WAYPOINT_RADIUS};
use super::suite::CaseSpec;

/// One own-ship/target encounter of a case.
#[derive(Clone, Debug, Serialize)]
pub struct EncounterReport {
    /// The target's name.
    pub target: String,
    /// The situation the suite expects.
    pub expected: Situation,
    /// Everything measured.
    pub metrics: PairMetrics,
    /// The verdict and score.
    pub verdict: Verdict,
}

/// One run of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CaseReport {
    /// The case's name.
    pub case: String,
    /// Its family.
    pub family: String,
    /// Which repeat this is (0 first).
    pub repeat: u64,
    /// The seed it ran with.
    pub seed: u64,
    /// Waypoint reached, no collision with a vessel or terrain, every target passed at or
    /// beyond the safe distance.
    pub success: bool,
    /// Whether the own ship reached its waypoint.
    pub reached: bool,
    /// The targets the own ship collided with.
    pub collided_with: Vec<String>,
    /// Whether the own ship touched terrain.
    pub terrain_contact: bool,
    /// Smallest distance between centres to any target, m.
    pub min_separation: f64,
    /// Mean of the encounters' scores, in [0, 1] (0 after any collision).
    pub score: f64,
    /// Whether every encounter's verdict passed.
    pub colreg_passed: bool,
    /// The own ship's route.
    pub route: RouteMetrics,
    /// The encounters, one per target.
    pub encounters: Vec<EncounterReport>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time, s.
    pub wall_time_s: f64,
    /// The own ship's waypoint (east, north), m.
    pub waypoint: glam::DVec2,
    /// The tracks (for pictures; not in the JSON).
    #[serde(skip)]
    pub tracks: Vec<Track>,
    /// The islands' heightmaps (for pictures; not in the JSON).
    #[serde(skip)]
    pub islands: Vec<crate::terrain::Heightmap>,
}

/// The own ship's (track 0's) encounter with each target of `run`, in order: the target's
/// track, the pair's metrics and the verdict.
pub(crate) fn judge_targets<'a>(
    run: &'a CaseRun,
    p: &'a ScoreParams,
) -> impl Iterator<Item = (&'a Track, PairMetrics, Verdict)> + 'a {
    let own = &run.tracks[0];
    run.tracks[1..].iter().enumerate().map(move |(k, target)| {
        let metrics = pair_metrics(
            own,
            target,
            Some(&run.hull_gaps[k]),
            Some(&run.contacts[k]),
            p,
        );
        let verdict = judge(&metrics, p);
        (target, metrics, verdict)
    })
}

/// The report of a case's run.
pub fn score_case(case: &CaseSpec, repeat: u64, run: &CaseRun, p: &ScoreParams) -> CaseReport {
    let own = &run.tracks[0];
    let encounters: Vec<EncounterReport> = judge_targets(run, p)
        .enumerate()
        .map(|(k, (target, metrics, verdict))| EncounterReport {
            target: target.name.clone(),
            expected: case.targets[k].expect,
            metrics,
            verdict,
        })
        .collect();
    let route = route_metrics(own, run.waypoint, WAYPOINT_RADIUS);
    let collided_with: Vec<String> = encounters
        .iter()
        .filter(|e| e.metrics.collision)
        .map(|e| e.target.clone())
        .collect();
    let min_separation = encounters
        .iter()
        .map(|e| e.metrics.min_distance)
        .fold(f64::INFINITY, f64::min);
    let reached = route.reached_at.is_some();
    let collided = !collided_with.is_empty() || run.terrain_contact;
    let score = if collided || encounters.is_empty() {
        if collided { 0.0 } else { 1.0 }
    } else {
        encounters.iter().map(|e| e.verdict.score).sum::<f64>() / encounters.len() as f64
    };
    CaseReport {
        case: case.name.clone(),
        family: case.family(),
        repeat,
        seed: run.seed,
        success: reached && !collided && min_separation >= p.safe_distance,
        reached,
        collided_with,
        terrain_contact: run.terrain_contact,
        min_separation,
        score,
        colreg_passed: encounters.iter().all(|e| e.verdict.passed),
        route,
        encounters,
        sim_time_s: run.sim_time,
        wall_time_s: run.wall_time,
        waypoint: run.waypoint,
        tracks: run.tracks.clone(),
        islands: run.islands.clone(),
    }
}

/// The tally of a set of case runs.
#[derive(Clone, Debug, Serialize)]
pub struct Tally {
    /// The family (or `all`).
    pub family: String,
    /// Runs counted.
    pub runs: usize,
    /// Share of successful runs.
    pub success_rate: f64,
    /// Runs with a collision (with a vessel or terrain).
    pub collisions: usize,
    /// Runs in which the own ship touched terrain.
    pub terrain_collisions: usize,
    /// Share of runs whose every COLREG verdict passed.
    pub colreg_pass_rate: f64,
    /// Mean score.
    pub mean_score: f64,
    /// Median of the runs' smallest separations, m.
    pub median_min_separation: f64,
}

/// The tally of `cases` under `family`.
pub fn tally(family: &str, cases: &[&CaseReport]) -> Tally {
    let n = cases.len().max(1) as f64;
    let mut seps: Vec<f64> = cases.iter().map(|c| c.min_separation).collect();
    seps.sort_by(f64::total_cmp);
    let median = match seps.len() {
        0 => f64::NAN,
        k if k % 2 == 1 => seps[k / 2],
        k => 0.5 * (seps[k / 2 - 1] + seps[k / 2]),
    };
    Tally {
        family: family.to_owned(),
        runs: cases.len(),
        success_rate: cases.iter().filter(|c| c.success).count() as f64 / n,
        collisions: cases
            .iter()
            .filter(|c| !c.collided_with.is_empty() || c.terrain_contact)
            .count(),
        terrain_collisions: cases.iter().filter(|c| c.terrain_contact).count(),
        colreg_pass_rate: cases.iter().filter(|c| c.colreg_passed).count() as f64 / n,
        mean_score: cases.iter().map(|c| c.score).sum::<f64>() / n,
        median_min_separation: median,
    }
}

/// A whole evaluation.
#[derive(Clone, Debug, Serialize)]
pub struct SuiteReport {
    /// The suite's name.
    pub suite: String,
    /// The own ship's controller, as given.
    pub own: String,
    /// The score parameters used.
    pub params: ScoreParams,
    /// Per family, in order of first appearance, then `all`.
    pub tallies: Vec<Tally>,
    /// Every run.
    pub cases: Vec<CaseReport>,
    /// Wall-clock time of the whole evaluation, s.
    pub wall_time_s: f64,
    /// Stopped early (Ctrl-C, SIGTERM): the runs not begun are missing from `cases`.
    pub interrupted: bool,
}

impl SuiteReport {
    /// The report of `cases`, tallied by family.
    pub fn new(
        suite: &str,
        own: &str,
        params: ScoreParams,
        cases: Vec<CaseReport>,
        wall_time_s: f64,
    ) -> Self {
        let mut families: Vec<String> = Vec::new();
        for c in &cases {
            if !families.contains(&c.family) {
                families.push(c.family.clone());
            }
        }
        let mut tallies: Vec<Tally> = families
            .iter()
            .map(|f| {
                let of: Vec<&CaseReport> = cases.iter().filter(|c| &c.family == f).collect();
                tally(f, &of)
            })
            .collect();
        tallies.push(tally("all", &cases.iter().collect::<Vec<_>>()));
        Self {
            suite: suite.to_owned(),
            own: own.to_owned(),
            params,
            tallies,
            cases,
            wall_time_s,
            interrupted: false,
        }
    }

    /// The report as Markdown: a table per family and one row per run.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "# `{}` under `{}`\n\n{} runs in {:.1} s of wall time. Success: waypoint reached, no collision, every target passed at or beyond {} m (between centres).\n\n",
            self.suite,
            self.own,
            self.cases.len(),
            self.wall_time_s,
            self.params.safe_distance
        );
        if self.interrupted {
            out.push_str("**Interrupted**: the runs not begun before the stop are left out.\n\n");
        }
        out.push_str("| family | runs | success | collisions (terrain) | COLREG passed | mean score | median min. separation (m) |\n|---|---|---|---|---|---|---|\n");
        for t in &self.tallies {
            out.push_str(&format!(
                "| {} | {} | {:.0} % | {} ({}) | {:.0} % | {:.2} | {:.1} |\n",
                t.family,
                t.runs,
                100.0 * t.success_rate,
                t.collisions,
                t.terrain_collisions,
                100.0 * t.colreg_pass_rate,
                t.mean_score,
                t.median_min_separation
            ));
        }
        out.push_str("\n| case | repeat | success | situations | min. separation (m) | score | failures |\n|---|---|---|---|---|---|---|\n");
        for c in &self.cases {
            let situations: Vec<&str> = c
                .encounters
                .iter()
                .map(|e| e.metrics.situation.name())
                .collect();
            let failures: Vec<String> = c
                .encounters
                .iter()
                .flat_map(|e| {
                    e.verdict
                        .failures
                        .iter()
                        .map(move |f| format!("{}: {f}", e.target))
                })
                .chain(c.terrain_contact.then(|| "terrain contact".to_owned()))
                .chain((!c.reached).then(|| "waypoint not reached".to_owned()))
                .collect();
            out.push_str(&format!(
                "| {} | {} | {} | {} | {:.1} | {:.2} | {} |\n",
                c.case,
                c.repeat,
                if c.success { "yes" } else { "no" },
                situations.join(", "),
                c.min_separation,
                c.score,
                if failures.is_empty() {
                    "—".to_owned()
                } else {
                    failures.join("; ")
                }
            ));
        }
        out
    }
}
