//! Control: the 8-mode FSM, posture monitor and safe-mode supervisor (paper V, go2-facts.md §1.1–1.6).
//! Work in progress.
