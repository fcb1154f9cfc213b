//! Cell-list neighbour search for the throughflow SPH solver.
//!
//! Points are `[f64; D]` (D = 1, 2 or 3), optionally periodic per axis. The search is
//! parallel (rayon) yet deterministic: the output is identical for any thread count.
//! [`brute_force_neighbor_list`] is an O(N^2) twin with identical semantics, for tests.
//!
//! ```
//! use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};
//! let sbox = SearchBox::new([0.0, 0.0], [1.0, 1.0], [true, false]).unwrap();
//! let points = [[0.05, 0.5], [0.95, 0.5], [0.5, 0.5]];
//! let radii = [0.2; 3];
//! let mut search = NeighborSearch::new();
//! let mut list = NeighborList::default();
//! search.update(&sbox, &points, &radii, &mut list).unwrap();
//! assert_eq!(list.neighbors(0), &[1]); // across the periodic boundary
//! assert!(list.neighbors(2).is_empty());
//! ```

mod brute_force;
mod chunk_worker;
mod error;
mod grid;
mod neighbor_list;
mod search;
mod search_box;
mod validate;
mod within;

pub use brute_force::brute_force_neighbor_list;
pub use error::NeighborError;
pub use neighbor_list::NeighborList;
pub use search::NeighborSearch;
pub use search_box::SearchBox;
