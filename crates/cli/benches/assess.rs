//! Placeholder until the assess bench lands.
fn main() {}
