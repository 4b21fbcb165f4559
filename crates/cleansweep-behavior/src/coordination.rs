//! Coordination operators over member outputs (the FSA's state logic lives in [`crate::mind`],
//! which owns the state; its conditions are [`crate::assemblage::Condition`]).

use crate::assemblage::Activation;
use crate::motor::Action;
use cleansweep_world::Vec2;

/// Cooperative: the weighted vector sum of the members that have output; the vacuum is on when any
/// member turns it on. No normalisation: the robot clips the final command to its maximum speed.
pub fn sum(outputs: impl Iterator<Item = (f64, Action)>) -> Action {
    let mut acc = Action::NONE;
    for (gain, a) in outputs {
        sum_into(&mut acc, gain, a);
    }
    acc
}

/// Add one weighted member output into a running cooperative sum.
#[inline]
pub fn sum_into(acc: &mut Action, gain: f64, a: Action) {
    if a.present {
        acc.v += a.v * gain;
        acc.vacuum |= a.vacuum;
        acc.mop |= a.mop;
        acc.broadcast |= a.broadcast;
        acc.claim = acc.claim.or(a.claim);
        acc.charge |= a.charge;
        acc.present = true;
    }
}

/// Competitive: the first member with output passes through (scaled by its gain).
pub fn priority(outputs: impl Iterator<Item = (f64, Action)>) -> Action {
    for (gain, a) in outputs {
        if a.present {
            return Action { v: a.v * gain, ..a };
        }
    }
    Action::NONE
}

/// Competitive: the member whose weighted vector is longest passes through (first one on a tie).
pub fn max(outputs: impl Iterator<Item = (f64, Action)>) -> Action {
    let mut best: Option<(f64, Action)> = None;
    for (gain, a) in outputs {
        if a.present {
            let v: Vec2 = a.v * gain;
            let m = v.norm2();
            if best.is_none_or(|(bm, _)| m > bm) {
                best = Some((m, Action { v, ..a }));
            }
        }
    }
    best.map_or(Action::NONE, |(_, a)| a)
}

/// Competitive: one cycle of spreading activation (Maes 1989) over `net`, given which propositions hold
/// (`truth`, bit `k` for proposition `k`). `levels` are the modules' activations, carried from cycle to
/// cycle; `inc` is scratch of the same length. Returns the most active executable module (the first of
/// equals), or `None` when no module is executable.
///
/// In order, each adding to the levels of the cycle before:
/// 1. from the situation: each true proposition gives φ, shared among the modules that need it, and
///    each of those takes its share over its number of preconditions;
/// 2. from the goals: each goal that does not hold gives γ, shared the same way among its achievers;
/// 3. forward: an executable module spreads its level times φ/γ through each effect that does not
///    hold yet to the modules that need it;
/// 4. backward: a module that is not executable spreads its level through each precondition that does
///    not hold to the modules that achieve it;
/// 5. decay: all levels are scaled so that their mean is π.
///
/// Maes lowers a threshold by a tenth each cycle no module is above it; a robot must act every cycle, so
/// here the threshold falls within the cycle, which selects the most active executable module.
pub fn spread(net: &Activation, truth: u64, levels: &mut [f64], inc: &mut [f64]) -> Option<usize> {
    let holds = |p: usize| truth & (1u64 << p) != 0;
    let e = &net.energies;
    let executable = |m: usize| net.modules[m].pre.iter().all(|&p| holds(p));
    inc.iter_mut().for_each(|x| *x = 0.0);
    // 1. the situation
    for (p, needers) in net.needed_by.iter().enumerate() {
        if holds(p) && !needers.is_empty() {
            let share = e.state / needers.len() as f64;
            for &m in needers {
                inc[m] += share / net.modules[m].pre.len() as f64;
            }
        }
    }
    // 2. the goals
    for &g in &net.goals {
        let achievers = &net.achieved_by[g];
        if !holds(g) && !achievers.is_empty() {
            let share = e.goal / achievers.len() as f64;
            for &m in achievers {
                inc[m] += share / net.modules[m].adds.len() as f64;
            }
        }
    }
    // 3 and 4: spreading, from the levels of the cycle before
    for (m, module) in net.modules.iter().enumerate() {
        let a = levels[m];
        if a == 0.0 {
            continue;
        }
        if executable(m) {
            for &p in module.adds.iter().filter(|&&p| !holds(p)) {
                let to = &net.needed_by[p];
                for &n in to {
                    inc[n] += a * (e.state / e.goal)
                        / (to.len() as f64 * net.modules[n].pre.len() as f64);
                }
            }
        } else {
            for &p in module.pre.iter().filter(|&&p| !holds(p)) {
                let to = &net.achieved_by[p];
                for &n in to {
                    inc[n] += a / (to.len() as f64 * net.modules[n].adds.len() as f64);
                }
            }
        }
    }
    // 5. decay back to the mean
    let mut total = 0.0;
    for (l, i) in levels.iter_mut().zip(inc.iter()) {
        *l += i;
        total += *l;
    }
    if total > 0.0 {
        let scale = e.mean * levels.len() as f64 / total;
        levels.iter_mut().for_each(|l| *l *= scale);
    }
    let mut best: Option<usize> = None;
    for m in (0..net.modules.len()).filter(|&m| executable(m)) {
        if best.is_none_or(|b| levels[m] > levels[b]) {
            best = Some(m);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn a(x: f64, y: f64) -> Action {
        Action::vector(Vec2::new(x, y))
    }

    #[test]
    fn sum_weights_and_skips_absent() {
        let out = sum([
            (2.0, a(1.0, 0.0)),
            (0.5, a(0.0, 2.0)),
            (9.0, Action::NONE),
            (
                1.0,
                Action {
                    vacuum: true,
                    present: true,
                    ..Action::NONE
                },
            ),
        ]
        .into_iter());
        assert_eq!(
            out,
            Action {
                v: Vec2::new(2.0, 1.0),
                vacuum: true,
                present: true,
                ..Action::NONE
            }
        );
        assert_eq!(sum([(1.0, Action::NONE)].into_iter()), Action::NONE);
    }

    #[test]
    fn priority_takes_the_first_with_output() {
        let out =
            priority([(1.0, Action::NONE), (3.0, a(0.0, 1.0)), (1.0, a(5.0, 5.0))].into_iter());
        assert_eq!(out, a(0.0, 3.0));
    }

    #[test]
    fn max_takes_the_longest() {
        let out = max([(1.0, a(1.0, 0.0)), (0.1, a(5.0, 0.0)), (1.0, a(0.0, -2.0))].into_iter());
        assert_eq!(out, a(0.0, -2.0));
    }
}

#[cfg(test)]
mod spreading {
    use super::*;
    use crate::assemblage::{
        Builder, Condition, Energies, ModuleSpec, Node, Operator, Proposition,
    };

    /// The vacuuming network: forage (needs not-dirt, adds dirt), acquire (needs dirt, adds over),
    /// vacuum (needs over, adds clean), goal clean.
    fn network() -> Activation {
        let mut b = Builder::new();
        let n = b.schema("noise", &[], &[]).unwrap();
        let a = b.coordinate("sum", &[(n, 1.0)]).unwrap();
        let dd = b.schema("detect_dirt", &[], &[]).unwrap();
        let od = b.schema("over_dirt", &[], &[]).unwrap();
        let dirt = Proposition::Sensed(Condition::on(dd));
        let over = Proposition::Sensed(Condition::on(od));
        let no_dirt = Proposition::Sensed(Condition::not(Condition::on(dd)));
        let clean = Proposition::Goal("clean".into());
        let m = |name, pre: Vec<Proposition>, adds: Vec<Proposition>| ModuleSpec {
            name,
            node: a,
            pre,
            adds,
        };
        let id = b
            .activation(
                &[a],
                vec![
                    m("forage", vec![no_dirt.clone()], vec![dirt.clone()]),
                    m("acquire", vec![dirt.clone()], vec![over.clone()]),
                    m("vacuum", vec![over.clone()], vec![clean.clone()]),
                ],
                vec![clean],
                Energies::default(),
            )
            .unwrap();
        let g = b.finish(id).unwrap();
        match &g.nodes[g.root] {
            Node::Coordinator {
                op: Operator::Activation(n),
                ..
            } => n.clone(),
            _ => unreachable!(),
        }
    }

    /// The truth word for (dirt detected, over dirt), in the network's proposition order.
    fn truth(net: &Activation, dirt: bool, over: bool) -> u64 {
        let mut t = 0;
        for (k, p) in net.propositions.iter().enumerate() {
            let holds = match p {
                Proposition::Sensed(Condition::Percept(_)) if k == 1 => dirt,
                Proposition::Sensed(Condition::Not(_)) => !dirt,
                Proposition::Sensed(Condition::Percept(_)) => over,
                _ => false,
            };
            if holds {
                t |= 1 << k;
            }
        }
        t
    }

    #[test]
    fn the_most_active_executable_module_acts_and_levels_keep_their_mean() {
        let net = network();
        // propositions in order of first mention: not-dirt, dirt, over, clean
        assert_eq!(net.propositions.len(), 4);
        assert_eq!(net.needed_by[1], vec![1]);
        assert_eq!(net.achieved_by[3], vec![2]);
        let mut levels = vec![0.0; 3];
        let mut inc = vec![0.0; 3];
        // no dirt in sight: only forage can run
        assert_eq!(
            spread(&net, truth(&net, false, false), &mut levels, &mut inc),
            Some(0)
        );
        let mean = levels.iter().sum::<f64>() / 3.0;
        assert!((mean - 20.0).abs() < 1e-9, "{levels:?}");
        // goal energy flows back: vacuum (not executable) feeds acquire, acquire feeds forage
        for _ in 0..20 {
            spread(&net, truth(&net, false, false), &mut levels, &mut inc);
        }
        assert!(levels[1] > 0.0 && levels[0] > 0.0, "{levels:?}");
        // dirt seen: acquire becomes executable and wins
        assert_eq!(
            spread(&net, truth(&net, true, false), &mut levels, &mut inc),
            Some(1)
        );
        // over dirt as well: acquire and vacuum both can run; vacuum, nearest the goal, wins within
        // a few cycles
        let mut chosen = None;
        for _ in 0..5 {
            chosen = spread(&net, truth(&net, true, true), &mut levels, &mut inc);
        }
        assert_eq!(chosen, Some(2), "{levels:?}");
    }

    #[test]
    fn nothing_executable_means_no_choice() {
        let net = network();
        let mut levels = vec![0.0; 3];
        let mut inc = vec![0.0; 3];
        // every precondition false (not-dirt and dirt alike): no module can run, energy still flows
        assert_eq!(spread(&net, 0, &mut levels, &mut inc), None);
        assert!(levels.iter().all(|l| l.is_finite()));
        assert!(
            (levels.iter().sum::<f64>() - 60.0).abs() < 1e-9,
            "{levels:?}"
        );
    }
}
