//! finer-planner: the class-guided planner of finer (the paper's seven-step procedure) and the
//! sampling-based baselines it is compared with.
//!
//! Not written yet. The planner will take a scene, a robot and a query, enumerate path classes
//! between start and goal with `finer-pathclass`, and realise a configuration-space path in
//! the best class by following that class's region channel, which is what lets it pass narrow
//! passages where uniform sampling stalls. This crate exposes no API until then.
#![deny(missing_docs)]
