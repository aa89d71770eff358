//! poise-saddle: the bipedal saddle space (Tiseo, Veluvolu & Ang 2018).
#![no_std]
#![forbid(unsafe_code)]
