//! Data sets of states the robot can be in: [`CollisionFree`] keeps only the rows in
//! which no two of the robot's bodies (nor a body and an obstacle) overlap.

use crate::{DataError, Dataset, Mode, RowWorkspace};
use rayon::prelude::*;
use robot_collision::CollisionModel;
use stragen_groups::Layout;
use stragen_groups::table::RowSource;

/// How many rows may be drawn per row kept before the robot is deemed almost always in
/// collision (an error, not an endless search).
pub const MAX_DRAWS_PER_ROW: u64 = 64;

/// Rows drawn per parallel batch while searching.
const BATCH: u64 = 4096;

/// A data set whose rows are the collision-free rows of another, in order: a workspace
/// data set's colliding draws are redrawn (the next draws taken), a babbling walk goes on
/// through contact and its rows in contact are left out, a sweep's joint stops at its
/// last free position when the next would touch (its remaining rows left out, the next
/// joints swept from there). The same parameters give the same rows.
#[derive(Debug, Clone)]
pub struct CollisionFree {
    data: Dataset,
    /// The underlying row index of every row kept (workspace, babble).
    index: Vec<u64>,
    /// A sweep's kept configurations (its joints' stops change the later rows).
    sweep: Option<Vec<Vec<f64>>>,
    drawn: u64,
}

impl CollisionFree {
    /// The first L (the data set's length) rows of `data` that `checker` finds free.
    ///
    /// A sweep keeps at most L rows (fewer when joints stop at contact).
    ///
    /// # Errors
    /// [`DataError::InvalidParameter`] for a sweep whose first row (every joint at its
    /// lower limit) is in collision; [`DataError::TooFewFree`] when fewer than L of
    /// [`MAX_DRAWS_PER_ROW`]·L rows are free; [`DataError::Collision`] for a checker of
    /// another robot.
    pub fn new(data: Dataset, checker: &CollisionModel) -> Result<CollisionFree, DataError> {
        if checker.model().dof() != data.model().dof()
            || checker.model().name() != data.model().name()
        {
            return Err(DataError::Collision(
                robot_collision::CollisionError::Options {
                    problem: "the collision checker is of another robot".to_owned(),
                },
            ));
        }
        if matches!(data.params().mode, Mode::Sweep) {
            return CollisionFree::sweep(data, checker);
        }
        let wanted = data.len();
        let limit = wanted.saturating_mul(MAX_DRAWS_PER_ROW);
        let dof = data.model().dof();
        let mut index = Vec::with_capacity(usize::try_from(wanted).unwrap_or(0));
        let mut drawn = 0;
        while (index.len() as u64) < wanted && drawn < limit {
            let end = (drawn + BATCH).min(limit);
            let free: Vec<u64> = (drawn..end)
                .into_par_iter()
                .map_init(
                    || (checker.data(), vec![0.0; dof]),
                    |(ws, q), i| {
                        data.configuration_into(i, q);
                        checker.is_free(ws, q).map(|free| free.then_some(i))
                    },
                )
                .collect::<Result<Vec<_>, _>>()?
                .into_iter()
                .flatten()
                .collect();
            let take = (wanted - index.len() as u64).min(free.len() as u64) as usize;
            // Drawn: up to the last row kept when the batch had more than enough.
            drawn = if take < free.len() {
                free[take - 1] + 1
            } else {
                end
            };
            index.extend_from_slice(&free[..take]);
        }
        if (index.len() as u64) < wanted {
            return Err(DataError::TooFewFree {
                free: index.len() as u64,
                drawn,
                wanted,
            });
        }
        Ok(CollisionFree {
            data,
            index,
            sweep: None,
            drawn,
        })
    }

    /// A sweep whose joints stop at contact (see [`CollisionFree`]).
    fn sweep(data: Dataset, checker: &CollisionModel) -> Result<CollisionFree, DataError> {
        let order = data.joint_order().to_vec();
        let mut stopped: Vec<Option<f64>> = vec![None; order.len()];
        let mut kept: Vec<Vec<f64>> = Vec::new();
        let mut ws = checker.data();
        let mut q = vec![0.0; data.model().dof()];
        for i in 0..data.len() {
            let moving = data.sweeping(i);
            if moving.is_some_and(|c| stopped[c].is_some()) {
                continue;
            }
            data.configuration_into(i, &mut q);
            for (c, &a) in order.iter().enumerate() {
                if let Some(v) = stopped[c] {
                    q[a] = v;
                }
            }
            if checker.is_free(&mut ws, &q)? {
                kept.push(q.clone());
                continue;
            }
            match (moving, kept.last()) {
                (Some(c), Some(last)) => stopped[c] = Some(last[order[c]]),
                _ => {
                    return Err(DataError::InvalidParameter {
                        what: "mode",
                        value: "sweep".to_owned(),
                        reason: "a collision-free sweep starts with every joint at its lower limit, and that configuration is in collision",
                    });
                }
            }
        }
        Ok(CollisionFree {
            drawn: data.len(),
            data,
            index: Vec::new(),
            sweep: Some(kept),
        })
    }

    /// Rows of the underlying walk drawn to find these (kept and left out).
    pub fn drawn(&self) -> u64 {
        self.drawn
    }

    /// The underlying data set.
    pub fn dataset(&self) -> &Dataset {
        &self.data
    }

    /// The underlying row of row `i` (`None` in a sweep, whose stops change its rows).
    pub fn source_row(&self, i: u64) -> Option<u64> {
        self.index.get(i as usize).copied()
    }
}

impl RowSource for CollisionFree {
    type Workspace = RowWorkspace;

    fn layout(&self) -> &Layout {
        self.data.layout()
    }

    fn len(&self) -> u64 {
        self.sweep.as_ref().map_or(self.index.len(), Vec::len) as u64
    }

    fn workspace(&self) -> RowWorkspace {
        self.data.workspace()
    }

    fn row_into(&self, ws: &mut RowWorkspace, i: u64, out: &mut [f64]) {
        match &self.sweep {
            Some(kept) => {
                ws.q.copy_from_slice(&kept[i as usize]);
                self.data.rows.fill(ws, out);
            }
            None => self.data.row_into(ws, self.index[i as usize], out),
        }
    }
}
