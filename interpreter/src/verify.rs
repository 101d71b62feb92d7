//! Exhaustive verification of a grammar system against the discrete cockpit model.
//!
//! The explored state is the product of every grammar's state and the model's state. From each
//! state, every planner command is tried with **every** choice the system could make (all
//! feasible central triples, every component option that keeps the dispatch feasible), found by
//! replaying the reaction under scripted choices. Breadth first, so the first path to anything
//! is a shortest one; states are interned. Reported: states and transitions explored, every
//! reachable model violation (once per kind and terminal) with a shortest counterexample —
//! a command stream and the choices that `chauffeur generate --policy scripted` replays —,
//! deadlocks (states from which no command sequence can finish), and planner commands never
//! accepted anywhere. A bound on states stops it; the report then says it is not exhaustive.

use crate::binding::BindingSet;
use crate::model::{CockpitModel, Violation};
use crate::referee::Referee;
use chauffeur_grammar::generator::{Config, GenerateError, ScriptedPolicy};
use chauffeur_grammar::system::{System, SystemGenerator, SystemReaction, SystemState};
use std::collections::{HashMap, VecDeque};

/// Options of a verification.
#[derive(Clone, Debug)]
pub struct VerifyConfig {
    /// Stop after this many states.
    pub max_states: usize,
    /// The generator's options (mode and bounds); its cache limit is ignored (a search must not
    /// clear the caches it keeps snapshots of).
    pub generator: Config,
}

impl Default for VerifyConfig {
    fn default() -> VerifyConfig {
        VerifyConfig {
            max_states: 1_000_000,
            generator: Config::default(),
        }
    }
}

/// How to reach a state or a finding: planner commands, and the scripted choices made on the
/// way (one list per command, concatenated in order for `--choices`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Path {
    /// The commands, in order.
    pub commands: Vec<String>,
    /// Every choice made, in order (index among the options at that choice).
    pub choices: Vec<usize>,
}

impl Path {
    /// This path followed by one more command (if any) and its choices.
    fn then(&self, command: Option<&str>, choices: &[usize]) -> Path {
        Path {
            commands: self
                .commands
                .iter()
                .cloned()
                .chain(command.map(str::to_string))
                .collect(),
            choices: self.choices.iter().chain(choices).copied().collect(),
        }
    }
}

/// A reachable model violation with a shortest way to it.
#[derive(Clone, Debug)]
pub struct Finding {
    /// The violation (the first one of its kind and terminal found).
    pub violation: Violation,
    /// The commands and choices that reproduce it; the violation happens on the last command
    /// (or at end of input when `at_end`).
    pub path: Path,
    /// Whether it happens at end of input.
    pub at_end: bool,
}

/// What a verification found.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// States explored.
    pub n_states: usize,
    /// Transitions (command outcomes) explored.
    pub n_transitions: usize,
    /// Whether the state bound stopped the search.
    pub truncated: bool,
    /// Reachable violations, once per (kind, terminal), shortest first.
    pub violations: Vec<Finding>,
    /// Shortest paths to states from which no command sequence can finish (at most 10).
    pub deadlocks: Vec<Path>,
    /// Number of such states.
    pub n_deadlocks: usize,
    /// Planner commands accepted in no explored state.
    pub never_accepted: Vec<String>,
}

impl Report {
    /// Whether nothing was found.
    pub fn is_clean(&self) -> bool {
        self.violations.is_empty() && self.n_deadlocks == 0 && self.never_accepted.is_empty()
    }
}

struct Node {
    state: SystemState,
    model: CockpitModel,
    parent: Option<(usize, String, Vec<usize>)>,
}

/// Every outcome of `action` from the generator's current state, over every choice: the
/// reaction, the choices made and the state after it. The generator is left where it started.
fn outcomes(
    generator: &mut SystemGenerator<'_, ScriptedPolicy>,
    start: &SystemState,
    mut action: impl FnMut(
        &mut SystemGenerator<'_, ScriptedPolicy>,
    ) -> Result<SystemReaction, GenerateError>,
) -> Result<Vec<(SystemReaction, Vec<usize>, SystemState)>, GenerateError> {
    let mut out = Vec::new();
    let mut script: Vec<usize> = Vec::new();
    loop {
        generator.restore(start);
        generator.policy_mut().reset(&script);
        let reaction = action(generator)?;
        let made = generator.policy_mut().made().to_vec();
        out.push((
            reaction,
            made.iter().map(|&(c, _)| c).collect(),
            generator.snapshot(),
        ));
        // The next branch: the last choice with an option left, one further.
        let Some(last) = made.iter().rposition(|&(chosen, n)| chosen + 1 < n) else {
            break;
        };
        script = made[..last].iter().map(|&(c, _)| c).collect();
        script.push(made[last].0 + 1);
    }
    generator.restore(start);
    Ok(out)
}

fn path_to(nodes: &[Node], mut idx: usize) -> Path {
    let mut steps = Vec::new();
    while let Some((parent, command, choices)) = &nodes[idx].parent {
        steps.push((command.clone(), choices.clone()));
        idx = *parent;
    }
    steps.reverse();
    Path {
        commands: steps.iter().map(|(c, _)| c.clone()).collect(),
        choices: steps.into_iter().flat_map(|(_, c)| c).collect(),
    }
}

fn emitted_names(system: &System, reaction: &SystemReaction) -> Vec<String> {
    reaction
        .emitted()
        .iter()
        .map(|&(c, t)| system.qualified_terminal(c, t))
        .collect()
}

/// Explores the system; `progress` is called now and then with (states, transitions).
pub fn verify(
    system: &System,
    bindings: &BindingSet,
    config: &VerifyConfig,
    mut progress: impl FnMut(usize, usize),
) -> Result<Report, String> {
    let generator_config = Config {
        cache_limit_bytes: usize::MAX,
        ..config.generator.clone()
    };
    let mut generator = SystemGenerator::new(system, generator_config, ScriptedPolicy::default())
        .map_err(|e| e.to_string())?;
    let commands = generator.planner_commands();
    let mut referee = Referee::new(bindings, CockpitModel::default());
    let mut index: HashMap<(SystemState, CockpitModel), usize> = HashMap::new();
    let mut nodes: Vec<Node> = Vec::new();
    let mut edges: Vec<Vec<usize>> = Vec::new();
    let start = (generator.snapshot(), CockpitModel::default());
    index.insert(start.clone(), 0);
    nodes.push(Node {
        state: start.0,
        model: start.1,
        parent: None,
    });
    edges.push(Vec::new());
    let mut report = Report::default();
    let mut seen_violations: HashMap<(String, String), ()> = HashMap::new();
    let mut accepted_somewhere = vec![false; commands.len()];
    let mut can_finish: Vec<bool> = Vec::new();
    let mut queue = VecDeque::from([0usize]);
    let mut record = |violations: Vec<Violation>, path: Path, at_end: bool, report: &mut Report| {
        for violation in violations {
            let key = (
                violation.kind.as_str().to_string(),
                violation.terminal.clone(),
            );
            if seen_violations.insert(key, ()).is_none() {
                report.violations.push(Finding {
                    violation,
                    path: path.clone(),
                    at_end,
                });
            }
        }
    };
    while let Some(idx) = queue.pop_front() {
        if idx % 1000 == 0 {
            progress(nodes.len(), report.n_transitions);
        }
        let state = nodes[idx].state.clone();
        let model = nodes[idx].model.clone();
        // Can the input end here? Every way of finishing, checked by the model too.
        let mut finishes = false;
        for (ending, choices, _) in
            outcomes(&mut generator, &state, |g| g.finish()).map_err(|e| e.to_string())?
        {
            if !ending.complete() {
                continue;
            }
            finishes = true;
            referee.set_model(model.clone());
            let (_, violations) = referee.apply(&emitted_names(system, &ending))?;
            // The path is only walked back when there is something to report.
            if !violations.is_empty() {
                let path = path_to(&nodes, idx).then(None, &choices);
                record(violations, path, true, &mut report);
            }
        }
        can_finish.push(finishes);
        for (command_idx, command) in commands.iter().enumerate() {
            let results = outcomes(&mut generator, &state, |g| g.react(command))
                .map_err(|e| e.to_string())?;
            for (reaction, choices, next_state) in results {
                if !reaction.is_accepted() {
                    continue;
                }
                accepted_somewhere[command_idx] = true;
                report.n_transitions += 1;
                referee.set_model(model.clone());
                let (_, violations) = referee.apply(&emitted_names(system, &reaction))?;
                if !violations.is_empty() {
                    let path = path_to(&nodes, idx).then(Some(command), &choices);
                    record(violations, path, false, &mut report);
                }
                let key = (next_state, referee.model().clone());
                let next = match index.get(&key) {
                    Some(&next) => next,
                    None if nodes.len() < config.max_states => {
                        let next = nodes.len();
                        index.insert(key.clone(), next);
                        nodes.push(Node {
                            state: key.0,
                            model: key.1,
                            parent: Some((idx, command.clone(), choices)),
                        });
                        edges.push(Vec::new());
                        queue.push_back(next);
                        next
                    }
                    None => {
                        report.truncated = true;
                        continue;
                    }
                };
                edges[idx].push(next);
            }
        }
    }
    progress(nodes.len(), report.n_transitions);
    report.n_states = nodes.len();
    // Deadlocks: states that reach no finishing state (backwards from the finishing ones).
    let mut reverse: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    for (from, targets) in edges.iter().enumerate() {
        for &to in targets {
            reverse[to].push(from);
        }
    }
    let mut alive: Vec<bool> = can_finish.clone();
    let mut stack: Vec<usize> = (0..nodes.len()).filter(|&i| alive[i]).collect();
    while let Some(node) = stack.pop() {
        for &from in &reverse[node] {
            if !alive[from] {
                alive[from] = true;
                stack.push(from);
            }
        }
    }
    // Only states whose successors were all explored can be judged.
    let dead: Vec<usize> = (0..nodes.len()).filter(|&i| !alive[i]).collect();
    report.n_deadlocks = if report.truncated { 0 } else { dead.len() };
    if !report.truncated {
        report.deadlocks = dead.iter().take(10).map(|&i| path_to(&nodes, i)).collect();
    }
    report.never_accepted = commands
        .iter()
        .zip(&accepted_somewhere)
        .filter(|(_, &accepted)| !accepted)
        .map(|(c, _)| c.clone())
        .collect();
    Ok(report)
}
