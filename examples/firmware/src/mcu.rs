//! Everything that touches the hardware: vector table entries, SysTick, DWT, the sensor
//! and output buffers. The control logic is in the library (`poise_firmware`).

use core::cell::RefCell;
use core::panic::PanicInfo;
use core::sync::atomic::{AtomicU32, Ordering, compiler_fence};

use cortex_m::interrupt::{self, Mutex};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::{DWT, Peripherals};
use cortex_m_rt::{entry, exception};
use nalgebra::Vector2;
use poise::{AssessorSettings, Subject};
use poise_firmware::{
    Controller, FootKinematics, JointReading, RECORD_WORDS, TickInput, WalkPlanner, encode,
};

/// Core clock of the target MCU (Hz): an STM32F405/F407 at full speed.
const SYSCLK_HZ: u32 = 168_000_000;
/// Control rate (Hz).
const TICK_HZ: u32 = 1_000;

/// Sensor buffer layout, one f32 (or bitmask) per word: 7 left joint angles, 7 right,
/// pelvis yaw/pitch/roll (rad), then the foot switches (bit 0 left heel, 1 left toe,
/// 2 right heel, 3 right toe). A DMA channel (encoders over SPI, IMU over I²C) fills it
/// on a real board.
const SENSOR_WORDS: usize = 18;
const SWITCHES: usize = 17;

/// The sensor buffer (see [`SENSOR_WORDS`]).
static SENSORS: [AtomicU32; SENSOR_WORDS] = [const { AtomicU32::new(0) }; SENSOR_WORDS];

/// The output buffer: the latest tick's record (`poise_firmware::record`).
#[unsafe(no_mangle)]
static POISE_OUTPUT: [AtomicU32; RECORD_WORDS] = [const { AtomicU32::new(0) }; RECORD_WORDS];
/// Sequence lock of [`POISE_OUTPUT`]: odd while a tick writes it. A reader copies the
/// record and accepts it if the sequence was even and unchanged around the copy.
#[unsafe(no_mangle)]
static POISE_OUTPUT_SEQ: AtomicU32 = AtomicU32::new(0);
/// Cycles (DWT CYCCNT) of the last tick and the worst tick so far.
#[unsafe(no_mangle)]
static POISE_TICK_CYCLES: [AtomicU32; 2] = [const { AtomicU32::new(0) }; 2];
/// Set-up status: 0 running, 1 peripherals taken, 2 controller set-up failed.
#[unsafe(no_mangle)]
static POISE_STATUS: AtomicU32 = AtomicU32::new(0);

/// What the SysTick handler owns.
struct Firmware {
    controller: Controller,
    kinematics: FootKinematics,
    planner: WalkPlanner,
    ticks: u32,
}

/// A slot for the [`Firmware`] with an explicit zero tag for "empty", so that the
/// statics holding it start as zeros in `.bss` (an `Option`'s niche would put a
/// non-zero pattern in `.data` and cost its size in flash for the initial image).
// Large by design: the slot *is* the storage of the controller, in a static.
#[allow(clippy::large_enum_variant)]
#[repr(u8)]
enum Slot {
    Empty = 0,
    Ready(Firmware) = 1,
}

/// Hands the set-up state from `main` to the first SysTick.
static HANDOFF: Mutex<RefCell<Slot>> = Mutex::new(RefCell::new(Slot::Empty));

/// The demo subject: 75 kg, 1.75 m.
const MASS: f64 = 75.0;
const HEIGHT: f64 = 1.75;

fn setup() -> Option<Firmware> {
    let subject = Subject::from_height(MASS, HEIGHT);
    let kinematics = FootKinematics::new(HEIGHT, MASS, subject.foot_width).ok()?;
    let z_c = 0.57 * HEIGHT;
    let controller = Controller::new(
        AssessorSettings::default(),
        subject,
        &Controller::preview_settings(z_c),
        Vector2::zeros(),
    )
    .ok()?;
    let planner = WalkPlanner::new(0.3, 0.2).ok()?;
    Some(Firmware {
        controller,
        kinematics,
        planner,
        ticks: 0,
    })
}

#[entry]
fn main() -> ! {
    let Some(mut cp) = Peripherals::take() else {
        POISE_STATUS.store(1, Ordering::Relaxed);
        loop {
            cortex_m::asm::wfi();
        }
    };
    cp.DCB.enable_trace();
    cp.DWT.enable_cycle_counter();
    // A board without sensors reads a standing posture: both feet flat, knees 0.1 rad.
    for (i, knee) in [(3, 0.1f32), (10, 0.1)] {
        if let Some(w) = SENSORS.get(i) {
            w.store(knee.to_bits(), Ordering::Relaxed);
        }
    }
    if let Some(w) = SENSORS.get(SWITCHES) {
        w.store(0b1111, Ordering::Relaxed);
    }
    match setup() {
        Some(fw) => interrupt::free(|cs| {
            if let Ok(mut slot) = HANDOFF.borrow(cs).try_borrow_mut() {
                *slot = Slot::Ready(fw);
            }
        }),
        None => POISE_STATUS.store(2, Ordering::Relaxed),
    }
    let mut syst = cp.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(SYSCLK_HZ / TICK_HZ - 1);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
    loop {
        cortex_m::asm::wfi();
    }
}

fn read_f32(i: usize) -> f32 {
    SENSORS
        .get(i)
        .map_or(f32::NAN, |w| f32::from_bits(w.load(Ordering::Relaxed)))
}

fn read_sensors(t: f64) -> JointReading {
    let mut left = [0.0f32; 7];
    let mut right = [0.0f32; 7];
    for (k, a) in left.iter_mut().enumerate() {
        *a = read_f32(k);
    }
    for (k, a) in right.iter_mut().enumerate() {
        *a = read_f32(7 + k);
    }
    let sw = SENSORS
        .get(SWITCHES)
        .map_or(0, |w| w.load(Ordering::Relaxed));
    JointReading {
        t,
        left,
        right,
        pelvis_ypr: [read_f32(14), read_f32(15), read_f32(16)],
        heel: [sw & 1 != 0, sw & 4 != 0],
        toe: [sw & 2 != 0, sw & 8 != 0],
    }
}

/// The work of one tick (the function the no-panic check starts from, with SysTick).
#[inline(never)]
#[unsafe(no_mangle)]
fn poise_tick(fw: &mut Firmware) {
    let t = f64::from(fw.ticks) / f64::from(TICK_HZ);
    let reading = read_sensors(t);
    let sample = fw.kinematics.sample(&reading);
    let ahead = t + poise_firmware::tick::preview_lead();
    let input = TickInput {
        sample,
        zmp_ahead: fw.planner.zmp_at(ahead),
    };
    let out = fw.controller.tick(&input);
    let record = encode(&out);
    let seq = POISE_OUTPUT_SEQ.load(Ordering::Relaxed);
    POISE_OUTPUT_SEQ.store(seq.wrapping_add(1), Ordering::Relaxed);
    compiler_fence(Ordering::SeqCst);
    for (slot, w) in POISE_OUTPUT.iter().zip(record) {
        slot.store(w, Ordering::Relaxed);
    }
    compiler_fence(Ordering::SeqCst);
    POISE_OUTPUT_SEQ.store(seq.wrapping_add(2), Ordering::Relaxed);
    fw.ticks = fw.ticks.wrapping_add(1);
}

#[exception]
fn SysTick() {
    static mut STATE: Slot = Slot::Empty;
    let start = DWT::cycle_count();
    if let Slot::Empty = STATE {
        // Swap in place: no 9 KiB temporary on the handler's stack (and, unlike
        // `Cell::swap`, no run-time overlap check with a panic path).
        interrupt::free(|cs| {
            if let Ok(mut handoff) = HANDOFF.borrow(cs).try_borrow_mut() {
                core::mem::swap(&mut *handoff, STATE);
            }
        });
    }
    if let Slot::Ready(fw) = STATE {
        poise_tick(fw);
    }
    let cycles = DWT::cycle_count().wrapping_sub(start);
    let [last, worst] = &POISE_TICK_CYCLES;
    last.store(cycles, Ordering::Relaxed);
    if cycles > worst.load(Ordering::Relaxed) {
        worst.store(cycles, Ordering::Relaxed);
    }
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    // `--features prove-no-panic`: this symbol exists nowhere, so the link fails if
    // any panic path survives optimisation anywhere in the binary.
    #[cfg(feature = "prove-no-panic")]
    {
        unsafe extern "C" {
            fn poise_firmware_a_panic_path_was_linked() -> !;
        }
        unsafe { poise_firmware_a_panic_path_was_linked() }
    }
    #[cfg(not(feature = "prove-no-panic"))]
    {
        interrupt::disable();
        loop {
            cortex_m::asm::bkpt();
        }
    }
}
