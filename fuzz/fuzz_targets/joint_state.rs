#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| poise_cli::fuzz::joint_state(data));
