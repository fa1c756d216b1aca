//! Felis operator console (work in progress: see issue "Console").
