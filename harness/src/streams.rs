//! Random valid planner-command streams of a grammar system: at each step one of the commands
//! the system accepts in its present state and whose terminals the discrete model finds
//! executable (no limb moving what it does not hold, nothing out of range), drawn with a
//! seeded generator. What the property tests of the closed loop feed a scenario with.
//!
//! Not here: running the streams (that is [`crate::run`]), or shrinking them (a proptest
//! strategy over the seed and the length shrinks through them).

use chauffeur_grammar::generator::{Config, RandomPolicy};
use chauffeur_grammar::system::{System, SystemGenerator};
use chauffeur_interpreter::{BindingSet, CockpitModel, Referee, Violation, ViolationKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Whether a violation makes terminals impossible to execute as bound (rather than breaking a
/// driving rule, which is the grammars' business): the model's kinds before its driving rules.
pub fn unexecutable(violation: &Violation) -> bool {
    matches!(
        violation.kind,
        ViolationKind::AlreadyHolding
            | ViolationKind::LimbOnTwoControls
            | ViolationKind::NotHolding
            | ViolationKind::OutOfRange
            | ViolationKind::GearWithoutClutch
            | ViolationKind::PedalsSameFoot
            | ViolationKind::Unsynchronized
            | ViolationKind::PedalFoot
    )
}

/// Up to `max_len` planner commands, each drawn (from `seed`) among those valid after the ones
/// before: accepted by the system and executable on the model. Shorter if a state accepts
/// nothing executable. The same system, bindings and seed give the same stream.
pub fn valid_stream(
    system: &System,
    bindings: &BindingSet,
    seed: u64,
    max_len: usize,
) -> Result<Vec<String>, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut generator = SystemGenerator::new(system, Config::default(), RandomPolicy::new(seed))
        .map_err(|e| e.to_string())?;
    let commands = generator.planner_commands();
    let mut model = CockpitModel::default();
    let mut stream = Vec::new();
    for _ in 0..max_len {
        let before = generator.snapshot();
        let mut valid = Vec::new();
        for command in &commands {
            generator.restore(&before);
            let Ok(reaction) = generator.react(command) else {
                continue;
            };
            if !reaction.is_accepted() {
                continue;
            }
            let mut referee = Referee::new(bindings, model.clone());
            let (_, violations) = referee.apply(Some(command), reaction.emitted());
            if !violations.iter().any(unexecutable) {
                valid.push((
                    command.clone(),
                    generator.snapshot(),
                    referee.model().clone(),
                ));
            }
        }
        if valid.is_empty() {
            break;
        }
        let (command, after, model_after) = valid.swap_remove(rng.random_range(0..valid.len()));
        generator.restore(&after);
        model = model_after;
        stream.push(command);
    }
    Ok(stream)
}
