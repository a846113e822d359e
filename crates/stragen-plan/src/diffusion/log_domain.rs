//! The log-domain engine: every energy as its natural logarithm, the fallback for
//! layers the scaled engine cannot hold.

use super::{Field, Overflow};
use stragen_map::{Map, NodeId};

/// Energies as natural logarithms (−∞ = no energy), one `exp` per neighbour a step:
/// the fallback for layers the scaled engine cannot hold.
pub(super) struct LogDomain<'m> {
    pub(super) map: &'m Map,
    pub(super) log: Vec<f64>,
    pub(super) next: Vec<f64>,
    pub(super) log_mu: Vec<f64>,
    pub(super) active: Vec<u32>,
    pub(super) is_active: Vec<bool>,
    pub(super) target: u32,
}

impl<'m> LogDomain<'m> {
    pub(super) fn new(map: &'m Map, target: NodeId) -> LogDomain<'m> {
        let n = map.node_count();
        let mut log = vec![f64::NEG_INFINITY; n];
        log[target.index()] = 0.0;
        let log_mu = map
            .node_ids()
            .map(|m| -((map.degree(m) + 1) as f64).ln())
            .collect();
        let mut e = LogDomain {
            map,
            next: log.clone(),
            log,
            log_mu,
            active: Vec::new(),
            is_active: vec![false; n],
            target: target.0,
        };
        e.activate_around(target.0);
        e
    }

    pub(super) fn activate_around(&mut self, n: u32) {
        for &m in self.map.neighbor_indices(NodeId(n)) {
            if !self.is_active[m as usize] && m != self.target {
                self.is_active[m as usize] = true;
                self.active.push(m);
            }
        }
    }
}

impl Field for LogDomain<'_> {
    fn local(&self, n: NodeId) -> Option<u32> {
        (self.log[n.index()] > f64::NEG_INFINITY).then_some(n.0)
    }

    fn node(&self, local: u32) -> NodeId {
        NodeId(local)
    }

    fn reaches(&mut self, n: NodeId) -> bool {
        let labels = self.map.components().0;
        labels[n.index()] == labels[self.target as usize]
    }

    /// f(t+1, n) = μ_n·Σ_{j∈N(n)} f(t, j) for every node that can have energy; the
    /// target stays at 1.
    fn step(&mut self) -> Result<(), Overflow> {
        let count = self.active.len();
        for k in 0..count {
            let n = self.active[k];
            let neighbours = self.map.neighbor_indices(NodeId(n));
            let max = neighbours
                .iter()
                .map(|&j| self.log[j as usize])
                .fold(f64::NEG_INFINITY, f64::max);
            self.next[n as usize] = if max == f64::NEG_INFINITY {
                max
            } else {
                let sum: f64 = neighbours
                    .iter()
                    .map(|&j| (self.log[j as usize] - max).exp())
                    .sum();
                self.log_mu[n as usize] + max + sum.ln()
            };
        }
        for k in 0..count {
            let n = self.active[k];
            let had = self.log[n as usize] > f64::NEG_INFINITY;
            self.log[n as usize] = self.next[n as usize];
            if !had && self.log[n as usize] > f64::NEG_INFINITY {
                self.activate_around(n);
            }
        }
        Ok(())
    }

    fn neighbors(&self, local: u32, f: &mut dyn FnMut(u32)) {
        for &j in self.map.neighbor_indices(NodeId(local)) {
            f(j);
        }
    }

    fn key(&self, local: u32) -> (i64, u64) {
        // Order-preserving map of an f64 (−∞ included) to integers.
        let bits = self.log[local as usize].to_bits() as i64;
        let ordered = if bits < 0 { !(bits & i64::MAX) } else { bits };
        (ordered, 0)
    }
}
