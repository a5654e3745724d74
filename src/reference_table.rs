//! The reference solution as a results table with the contract's column names (DESIGN.md, "vbi run").

use vbi_reference::Solution;

use crate::table::SeriesTable;

/// `time`, `bridge.midspan.u`, `bridge.quarter.u`, `bridge.midspan.a`, each output point's
/// `bridge.point[k].u` and `bridge.point[k].a` (as `vbi run`), then for each sprung mass i
/// (1-based) `vehicle.body[i].u`, `vehicle.body[i].a` and `vehicle.contact[i].force`.
pub fn reference_table(solution: &Solution) -> SeriesTable {
    let mut t = SeriesTable::new(solution.time.clone());
    t.push("bridge.midspan.u", solution.midspan_u.clone());
    t.push("bridge.quarter.u", solution.quarter_u.clone());
    t.push("bridge.midspan.a", solution.midspan_a.clone());
    for (k, [u, a]) in solution.points.iter().enumerate() {
        t.push(format!("bridge.point[{}].u", k + 1), u.clone());
        t.push(format!("bridge.point[{}].a", k + 1), a.clone());
    }
    for (i, body) in solution.bodies.iter().enumerate() {
        t.push(format!("vehicle.body[{}].u", i + 1), body.u.clone());
        t.push(format!("vehicle.body[{}].a", i + 1), body.a.clone());
        t.push(format!("vehicle.contact[{}].force", i + 1), body.contact_force.clone());
    }
    t
}

/// Solves the reference problem of a parsed scenario; `origin` names it in errors.
pub fn solve_scenario(scenario: &vbi_scenario::Scenario, origin: &str) -> anyhow::Result<vbi_reference::Solution> {
    use anyhow::Context;
    let (crossing, options) = vbi_verification::scenario_reference::reference_problem(scenario)
        .with_context(|| format!("{origin}: no reference solution for this scenario"))?;
    vbi_reference::solve(&crossing, &options).with_context(|| format!("{origin}: the reference solution failed"))
}
