//! The main requirement of SPEC §1.2: no expansion without a command may run forever.
//!
//! The *leftmost graph* has an edge `A → B` (both non-commands) when a production
//! `A -> α B β` has every symbol of `α` either a terminal or a non-command that can be expanded
//! away without a command. Following the edge is exactly what the state update does: it expands
//! `A`, works through `α` (one branch finishes it without a command), and `B` is leftmost. A
//! command on the way stops the update, so edges stop there. The update terminates on every
//! input if and only if this graph has no cycle; each cyclic strongly connected component is one
//! diagnostic, with its shortest cycle through the component's entry spelled out.

use super::{command_free_productive, reach_tree};
use crate::diagnostic::{Code, Diagnostic, Label};
use crate::ir::{Grammar, NonterminalId, ProductionId, Symbol};
use std::collections::VecDeque;

#[derive(Clone, Copy, Debug)]
struct Edge {
    to: NonterminalId,
    production: ProductionId,
    position: usize,
}

fn leftmost_graph(grammar: &Grammar) -> Vec<Vec<Edge>> {
    let expandable = command_free_productive(grammar);
    let mut edges = vec![Vec::new(); grammar.n_nonterminals()];
    for (idx, production) in grammar.productions().iter().enumerate() {
        if grammar.is_command(production.lhs()) {
            continue;
        }
        for (position, symbol) in production.rhs().iter().enumerate() {
            let Symbol::Nonterminal(n) = *symbol else {
                continue;
            };
            if grammar.is_command(n) {
                break;
            }
            edges[production.lhs().as_usize()].push(Edge {
                to: n,
                production: ProductionId::new(idx),
                position,
            });
            if !expandable[n.as_usize()] {
                break;
            }
        }
    }
    edges
}

/// Strongly connected components (Tarjan's algorithm with an explicit stack, so a grammar with
/// a very long chain cannot overflow the call stack). Returns each node's component index.
fn components(edges: &[Vec<Edge>]) -> Vec<usize> {
    let n = edges.len();
    const UNSEEN: usize = usize::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut component = vec![UNSEEN; n];
    let mut stack = Vec::new();
    let mut next_index = 0;
    let mut n_components = 0;
    for root in 0..n {
        if index[root] != UNSEEN {
            continue;
        }
        // (node, next edge to look at)
        let mut work = vec![(root, 0usize)];
        index[root] = next_index;
        low[root] = next_index;
        next_index += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (node, ref mut edge_idx)) = work.last_mut() {
            if let Some(edge) = edges[node].get(*edge_idx) {
                *edge_idx += 1;
                let to = edge.to.as_usize();
                if index[to] == UNSEEN {
                    index[to] = next_index;
                    low[to] = next_index;
                    next_index += 1;
                    stack.push(to);
                    on_stack[to] = true;
                    work.push((to, 0));
                } else if on_stack[to] {
                    low[node] = low[node].min(index[to]);
                }
                continue;
            }
            work.pop();
            if let Some(&(parent, _)) = work.last() {
                low[parent] = low[parent].min(low[node]);
            }
            if low[node] == index[node] {
                while let Some(member) = stack.pop() {
                    on_stack[member] = false;
                    component[member] = n_components;
                    if member == node {
                        break;
                    }
                }
                n_components += 1;
            }
        }
    }
    component
}

fn hop_text(grammar: &Grammar, production: ProductionId, position: usize) -> String {
    let rhs = &grammar.production(production).rhs()[..=position];
    rhs.iter()
        .map(|&symbol| grammar.symbol_text(symbol))
        .collect::<Vec<_>>()
        .join(" ")
}

pub(super) fn command_free_cycles(grammar: &Grammar) -> Vec<Diagnostic> {
    let edges = leftmost_graph(grammar);
    let component = components(&edges);
    let via = reach_tree(grammar);
    let depth = |node: usize| {
        let mut depth = 0usize;
        let mut at = node;
        if at != grammar.start.as_usize() && via[at].is_none() {
            return usize::MAX;
        }
        while let Some((production, _)) = via[at] {
            at = grammar.production(production).lhs().as_usize();
            depth += 1;
        }
        depth
    };
    let n = edges.len();
    let mut members: Vec<Vec<usize>> = Vec::new();
    for (node, &c) in component.iter().enumerate() {
        if members.len() <= c {
            members.resize(c + 1, Vec::new());
        }
        members[c].push(node);
    }
    let mut diagnostics = Vec::new();
    let mut cyclic: Vec<&Vec<usize>> = members
        .iter()
        .filter(|nodes| {
            nodes.len() > 1
                || nodes
                    .first()
                    .is_some_and(|&x| edges[x].iter().any(|e| e.to.as_usize() == x))
        })
        .collect();
    cyclic.sort_by_key(|nodes| nodes.iter().copied().min());
    for nodes in cyclic {
        let Some(&entry) = nodes.iter().min_by_key(|&&x| (depth(x), x)) else {
            continue;
        };
        // Shortest cycle from the entry back to it, inside the component.
        let mut parent: Vec<Option<(usize, Edge)>> = vec![None; n];
        let mut queue = VecDeque::from([entry]);
        let mut closing = None;
        'search: while let Some(node) = queue.pop_front() {
            for edge in &edges[node] {
                let to = edge.to.as_usize();
                if component[to] != component[entry] {
                    continue;
                }
                if to == entry {
                    closing = Some((node, *edge));
                    break 'search;
                }
                if parent[to].is_none() {
                    parent[to] = Some((node, *edge));
                    queue.push_back(to);
                }
            }
        }
        let Some((last_node, last_edge)) = closing else {
            continue;
        };
        let mut cycle = vec![last_edge];
        let mut at = last_node;
        while at != entry {
            let Some((from, edge)) = parent[at] else {
                break;
            };
            cycle.push(edge);
            at = from;
        }
        cycle.reverse();
        let mut reach = Vec::new();
        let mut at = entry;
        while let Some((production, position)) = via[at] {
            reach.push((production, position));
            at = grammar.production(production).lhs().as_usize();
        }
        reach.reverse();

        let first_lhs = reach
            .first()
            .map(|&(production, _)| grammar.production(production).lhs())
            .unwrap_or(NonterminalId::new(entry));
        let mut spelled = grammar.nonterminal_name(first_lhs).to_string();
        for &(production, position) in &reach {
            spelled.push_str(" -> ");
            spelled.push_str(&hop_text(grammar, production, position));
        }
        for edge in &cycle {
            spelled.push_str(" -> ");
            spelled.push_str(&hop_text(grammar, edge.production, edge.position));
        }
        let emits_terminals = cycle.iter().any(|edge| {
            grammar.production(edge.production).rhs()[..edge.position]
                .iter()
                .any(|s| matches!(s, Symbol::Terminal(_)))
        });
        let entry_name = grammar.nonterminal_name(NonterminalId::new(entry));
        let what = if emits_terminals {
            "unbounded run of terminals without a command"
        } else {
            "left recursion without a command"
        };
        let closing_production = grammar.production(last_edge.production);
        let mut diagnostic = Diagnostic::new(
            Code::CommandFreeCycle,
            format!("{what}: {spelled}"),
            Label::new(
                closing_production.rhs_spans()[last_edge.position],
                format!("`{entry_name}` again, with no command since the last `{entry_name}`"),
            ),
        );
        for edge in &cycle[..cycle.len() - 1] {
            let production = grammar.production(edge.production);
            diagnostic = diagnostic.with_secondary(Label::new(
                production.rhs_spans()[edge.position],
                format!(
                    "`{}` leads to `{}`",
                    grammar.nonterminal_name(production.lhs()),
                    grammar.nonterminal_name(edge.to)
                ),
            ));
        }
        diagnostic = diagnostic
            .with_note("the generator expands the leftmost non-command nonterminal until a command is leftmost; along this cycle it never gets there")
            .with_help(format!(
                "put a command before the recursive `{entry_name}` (e.g. `{entry_name} -> 'x' Cmd {entry_name}` with Cmd in %commands), or remove the loop"
            ));
        diagnostics.push(diagnostic);
    }
    diagnostics
}
