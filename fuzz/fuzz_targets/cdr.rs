#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| poise_cli::fuzz::cdr(data));
