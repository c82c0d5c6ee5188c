//! # simbicon
//!
//! The SIMBICON walking controller (Yin, Loken & van de Panne 2007) for physics2d characters.
//! Not built yet: see the project's open issue "simbicon: the SIMBICON controller, characters
//! and gaits as data". This crate is a workspace member so the layout is in place.
#![forbid(unsafe_code)]
