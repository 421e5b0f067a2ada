//! A vector form (C's and ∂τ's carried wrenches, `dynamics::carried_lanes`) as a candidate of
//! the generated code: its scalar part and its 4-lane program, with the names used once put back.

use super::{flat_rows, Builder, Candidate};
use crate::dynamics::lanes::{LaneDef, LaneProgram};
use crate::expr::Expr;

/// A vector form: its scalar part (row-major, `cols` wide) and the lane program, names used once
/// put back.
pub(super) struct LaneCandidate {
    scalar: Vec<Expr>,
    cols: usize,
    program: LaneProgram<Expr>,
}

pub(super) fn lane_candidate(
    scalar: Vec<Vec<Expr>>,
    program: LaneProgram<Expr>,
    inline: &dyn Fn(&[Expr]) -> Vec<Expr>,
) -> LaneCandidate {
    let cols = scalar.first().map_or(0, Vec::len);
    // Every scalar the program reads, in one list, so that a name's uses are counted over all.
    let mut all = flat_rows(&scalar);
    let cells = all.len();
    for d in &program.defs {
        match d {
            LaneDef::Pack(x) => all.extend(x.iter().copied()),
            LaneDef::Lin(t) => all.extend(t.iter().map(|(_, c)| *c)),
        }
    }
    let mut all = inline(&all).into_iter();
    let scalar: Vec<Expr> = all.by_ref().take(cells).collect();
    let mut program = program;
    for d in program.defs.iter_mut() {
        match d {
            LaneDef::Pack(x) => {
                *x = std::array::from_fn(|_| {
                    all.next().expect("one inlined scalar per scalar read")
                });
            }
            LaneDef::Lin(t) => {
                for (_, c) in t.iter_mut() {
                    *c = all.next().expect("one inlined scalar per scalar read");
                }
            }
        }
    }
    LaneCandidate {
        scalar,
        cols,
        program,
    }
}

impl LaneCandidate {
    /// The scalar part's nodes and the vector code over the builder's graph.
    pub(super) fn nodes(&self, b: &mut Builder) -> Candidate {
        use denavit_codegen::LaneOp;
        let ids = self.scalar.iter().map(|e| b.node(*e)).collect();
        let ops = self
            .program
            .defs
            .iter()
            .map(|d| match d {
                LaneDef::Pack(x) => LaneOp::Pack(x.map(|e| b.node(e))),
                LaneDef::Lin(t) => LaneOp::Lin(t.iter().map(|(v, c)| (*v, b.node(*c))).collect()),
            })
            .collect();
        let entries = self
            .program
            .entries
            .iter()
            .map(|e| (e.row * self.cols + e.col, e.terms.clone()))
            .collect();
        Candidate {
            ids,
            lanes: Some(denavit_codegen::Lanes { ops, entries }),
        }
    }
}
