//! Exhaustive verification of a grammar system against the discrete cockpit model.
//!
//! The explored state is the product of every grammar's state and the model's state. From each
//! state, every planner command is tried with **every** choice the system could make (all
//! feasible central triples, every component option that keeps the dispatch feasible), found by
//! replaying the reaction under scripted choices. Breadth first, so the first path to anything
//! is a shortest one; states are interned. Reported: states and transitions explored, every
//! reachable model violation (once per kind and terminal) with a shortest counterexample —
//! a command stream and the choices that `chauffeur generate --policy scripted` replays —,
//! every task the central grammar offers where a component refuses it (the planner would send
//! it and nothing would happen), deadlocks (states from which no command sequence can finish),
//! and planner commands never accepted anywhere.
//!
//! Two bounds stop it: a number of states and an estimate of the memory the search holds (the
//! visited set, the queue, the graph and the generator's caches). A stopped search says which
//! bound stopped it; deadlocks and never-accepted commands are then not judged (an unexplored
//! state might finish, or accept the command), only the violations found are reported.

use crate::binding::BindingSet;
use crate::model::{CockpitModel, Violation};
use crate::referee::Referee;
use chauffeur_grammar::generator::{Config, GenerateError, ScriptedPolicy};
use chauffeur_grammar::system::{
    System, SystemGenerator, SystemIgnore, SystemReaction, SystemState,
};
use std::collections::{HashMap, VecDeque};
use std::mem::size_of;

/// Options of a verification.
#[derive(Clone, Debug)]
pub struct VerifyConfig {
    /// Stop before holding more than this many states.
    pub max_states: usize,
    /// Stop before the search's memory (estimated: visited set, queue, graph, generator caches)
    /// exceeds this many bytes.
    pub max_memory_bytes: usize,
    /// The generator's options (mode and bounds); its cache limit is ignored (a search must not
    /// clear the caches it keeps snapshots of: the caches count against `max_memory_bytes`
    /// instead).
    pub generator: Config,
}

impl Default for VerifyConfig {
    fn default() -> VerifyConfig {
        VerifyConfig {
            max_states: 1_000_000,
            max_memory_bytes: 1 << 30,
            generator: Config::default(),
        }
    }
}

/// Which bound stopped a search before it was exhaustive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// [`VerifyConfig::max_states`].
    States,
    /// [`VerifyConfig::max_memory_bytes`].
    Memory,
}

/// Why a verification could not run to an answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum VerifyError {
    /// The generator hit one of its bounds (forms, steps) or failed.
    Generate(GenerateError),
}

impl std::fmt::Display for VerifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VerifyError::Generate(error) => write!(f, "{error}"),
        }
    }
}

impl std::error::Error for VerifyError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            VerifyError::Generate(error) => Some(error),
        }
    }
}

impl From<GenerateError> for VerifyError {
    fn from(error: GenerateError) -> VerifyError {
        VerifyError::Generate(error)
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

/// A task the central grammar offers in a reachable state, which every way of carrying out is
/// refused by a component there: the planner sends it, and nothing happens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    /// The planner command.
    pub task: String,
    /// The component that refused (on the deepest attempt).
    pub component: String,
    /// The component command it refused, by system name.
    pub command: String,
    /// The commands and choices that reach the state; the task is the last command.
    pub path: Path,
}

/// What a verification found.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// States explored.
    pub n_states: usize,
    /// Transitions (command outcomes) explored.
    pub n_transitions: usize,
    /// The bound that stopped the search, or `None` if it was exhaustive.
    pub bounded_by: Option<Bound>,
    /// The search's estimated peak memory, bytes.
    pub memory_bytes: usize,
    /// Reachable violations, once per (kind, terminal, task — the task only for rules judged at
    /// a task's end), shortest first.
    pub violations: Vec<Finding>,
    /// Tasks offered but refused by a component, once per (task, component command), shortest
    /// first.
    pub refusals: Vec<Refusal>,
    /// Shortest paths to states from which no command sequence can finish (at most 10); only
    /// judged when exhaustive.
    pub deadlocks: Vec<Path>,
    /// Number of such states (0 when not exhaustive: not judged).
    pub n_deadlocks: usize,
    /// Planner commands accepted in no state; only judged when exhaustive (empty otherwise).
    pub never_accepted: Vec<String>,
}

impl Report {
    /// Whether the search explored every reachable state.
    pub fn is_exhaustive(&self) -> bool {
        self.bounded_by.is_none()
    }

    /// Whether anything was found: a violation or a refused task (found even by a bounded
    /// search), a deadlock or a command never accepted.
    pub fn has_findings(&self) -> bool {
        !self.violations.is_empty()
            || !self.refusals.is_empty()
            || self.n_deadlocks > 0
            || !self.never_accepted.is_empty()
    }

    /// Whether the search was exhaustive and found nothing.
    pub fn is_clean(&self) -> bool {
        self.is_exhaustive() && !self.has_findings()
    }
}

/// How a state was first reached: its parent, the command (index among the planner commands)
/// and the choices made.
type Parent = Option<(usize, usize, Vec<usize>)>;

/// A state of the search: every grammar's state and the model's.
type Key = (SystemState, CockpitModel);

/// Bytes a key holds on the heap.
fn heap_bytes(key: &Key) -> usize {
    key.0.heap_bytes() + key.1.heap_bytes()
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

fn path_to(parents: &[Parent], commands: &[String], mut idx: usize) -> Path {
    let mut steps = Vec::new();
    while let Some((parent, command, choices)) = &parents[idx] {
        steps.push((*command, choices.clone()));
        idx = *parent;
    }
    steps.reverse();
    Path {
        commands: steps.iter().map(|(c, _)| commands[*c].clone()).collect(),
        choices: steps.into_iter().flat_map(|(_, c)| c).collect(),
    }
}

/// The search's memory, estimated from capacities (deterministic, unlike the allocator's
/// figures): the visited set and the queue with what their keys hold on the heap, the parents
/// and the graph (counted twice: the deadlock pass builds its reverse), and the generator's
/// caches.
struct Memory {
    /// Heap bytes of every key in the visited set and in the queue.
    key_heap: usize,
    /// Heap bytes of the parents' choices.
    parent_heap: usize,
    /// Edges stored.
    n_edges: usize,
}

impl Memory {
    // `&Vec`, not a slice: the estimate needs the capacity.
    #[allow(clippy::ptr_arg)]
    fn bytes(
        &self,
        index: &HashMap<Key, usize>,
        queue: &VecDeque<(usize, Key)>,
        parents: &Vec<Parent>,
        cache_bytes: usize,
    ) -> usize {
        let nodes = parents.len();
        index.capacity() * (size_of::<(Key, usize)>() + 1)
            + queue.capacity() * size_of::<(usize, Key)>()
            + self.key_heap
            + parents.capacity() * size_of::<Parent>()
            + self.parent_heap
            + 2 * (nodes * size_of::<Vec<usize>>() + self.n_edges * size_of::<usize>())
            + nodes
            + cache_bytes
    }
}

/// Explores the system; `progress` is called now and then with (states, transitions).
pub fn verify(
    system: &System,
    bindings: &BindingSet,
    config: &VerifyConfig,
    mut progress: impl FnMut(usize, usize),
) -> Result<Report, VerifyError> {
    let generator_config = Config {
        cache_limit_bytes: usize::MAX,
        ..config.generator.clone()
    };
    let mut generator = SystemGenerator::new(system, generator_config, ScriptedPolicy::default())?;
    let commands = generator.planner_commands();
    let mut report = Report::default();
    if config.max_states == 0 {
        report.bounded_by = Some(Bound::States);
        return Ok(report);
    }
    let mut referee = Referee::new(bindings, CockpitModel::default());
    let mut index: HashMap<Key, usize> = HashMap::new();
    let mut parents: Vec<Parent> = Vec::new();
    let mut edges: Vec<Vec<usize>> = Vec::new();
    let start: Key = (generator.snapshot(), CockpitModel::default());
    let mut memory = Memory {
        key_heap: 2 * heap_bytes(&start),
        parent_heap: 0,
        n_edges: 0,
    };
    index.insert(start.clone(), 0);
    parents.push(None);
    edges.push(Vec::new());
    let mut queue = VecDeque::from([(0usize, start)]);
    let mut seen_violations: HashMap<(String, String, Option<String>), ()> = HashMap::new();
    let mut seen_refusals: HashMap<(usize, String), ()> = HashMap::new();
    let mut accepted_somewhere = vec![false; commands.len()];
    let mut can_finish: Vec<bool> = Vec::new();
    let mut record = |violations: Vec<Violation>, path: Path, at_end: bool, report: &mut Report| {
        for violation in violations {
            let key = (
                violation.kind.as_str().to_string(),
                violation.terminal.clone(),
                violation.task.clone(),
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
    'search: while let Some((idx, (state, model))) = queue.pop_front() {
        memory.key_heap = memory
            .key_heap
            .saturating_sub(state.heap_bytes() + model.heap_bytes());
        if idx % 1000 == 0 {
            progress(parents.len(), report.n_transitions);
        }
        // Can the input end here? Every way of finishing, checked by the model too.
        let mut finishes = false;
        for (ending, choices, _) in outcomes(&mut generator, &state, |g| g.finish())? {
            if !ending.complete() {
                continue;
            }
            finishes = true;
            referee.set_model(model.clone());
            let violations = referee.apply(None, ending.emitted()).1;
            // The path is only walked back when there is something to report.
            if !violations.is_empty() {
                let path = path_to(&parents, &commands, idx).then(None, &choices);
                record(violations, path, true, &mut report);
            }
        }
        can_finish.push(finishes);
        for (command_idx, command) in commands.iter().enumerate() {
            for (reaction, choices, next_state) in
                outcomes(&mut generator, &state, |g| g.react(command))?
            {
                // Without a central grammar every command is a component's own: one not valid
                // now is refused, and that is no finding.
                if let (
                    Some(_),
                    Some(SystemIgnore::Refused {
                        component,
                        command: refused,
                    }),
                ) = (system.central(), reaction.reason())
                {
                    if seen_refusals
                        .insert((command_idx, refused.clone()), ())
                        .is_none()
                    {
                        report.refusals.push(Refusal {
                            task: command.clone(),
                            component: component.clone(),
                            command: refused.clone(),
                            path: path_to(&parents, &commands, idx).then(Some(command), &choices),
                        });
                    }
                }
                if !reaction.is_accepted() {
                    continue;
                }
                accepted_somewhere[command_idx] = true;
                report.n_transitions += 1;
                referee.set_model(model.clone());
                let violations = referee.apply(Some(command), reaction.emitted()).1;
                if !violations.is_empty() {
                    let path = path_to(&parents, &commands, idx).then(Some(command), &choices);
                    record(violations, path, false, &mut report);
                }
                let key = (next_state, referee.model().clone());
                let next = match index.get(&key) {
                    Some(&next) => next,
                    None => {
                        if parents.len() >= config.max_states {
                            report.bounded_by = Some(Bound::States);
                            continue;
                        }
                        let next = parents.len();
                        let bytes = memory.bytes(&index, &queue, &parents, generator.cache_bytes());
                        report.memory_bytes = report.memory_bytes.max(bytes);
                        if bytes > config.max_memory_bytes {
                            report.bounded_by = Some(Bound::Memory);
                            break 'search;
                        }
                        memory.key_heap += 2 * heap_bytes(&key);
                        memory.parent_heap += choices.capacity() * size_of::<usize>();
                        index.insert(key.clone(), next);
                        parents.push(Some((idx, command_idx, choices)));
                        edges.push(Vec::new());
                        queue.push_back((next, key));
                        next
                    }
                };
                edges[idx].push(next);
                memory.n_edges += 1;
            }
        }
    }
    let bytes = memory.bytes(&index, &queue, &parents, generator.cache_bytes());
    report.memory_bytes = report.memory_bytes.max(bytes);
    progress(parents.len(), report.n_transitions);
    report.n_states = parents.len();
    if !report.is_exhaustive() {
        // Deadlocks and never-accepted commands are not judged on a partial graph.
        return Ok(report);
    }
    // Deadlocks: states that reach no finishing state (backwards from the finishing ones).
    let mut reverse: Vec<Vec<usize>> = vec![Vec::new(); parents.len()];
    for (from, targets) in edges.iter().enumerate() {
        for &to in targets {
            reverse[to].push(from);
        }
    }
    let mut alive: Vec<bool> = can_finish.clone();
    let mut stack: Vec<usize> = (0..parents.len()).filter(|&i| alive[i]).collect();
    while let Some(node) = stack.pop() {
        for &from in &reverse[node] {
            if !alive[from] {
                alive[from] = true;
                stack.push(from);
            }
        }
    }
    let dead: Vec<usize> = (0..parents.len()).filter(|&i| !alive[i]).collect();
    report.n_deadlocks = dead.len();
    report.deadlocks = dead
        .iter()
        .take(10)
        .map(|&i| path_to(&parents, &commands, i))
        .collect();
    report.never_accepted = commands
        .iter()
        .zip(&accepted_somewhere)
        .filter(|(_, &accepted)| !accepted)
        .map(|(c, _)| c.clone())
        .collect();
    Ok(report)
}
