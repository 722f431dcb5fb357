#include "neatpilot/fwexport/target_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "neatpilot/fwexport/host_build.hpp"
#include "neatpilot/fwexport/run_program.hpp"

namespace fwexport {
namespace {

namespace fs = std::filesystem;

// Betaflight: an RX provider in the shape of rx/msp.c and SITL's RX_PROVIDER_UDP. The network
// runs in the RX task from the gyro/accelerometer state; AUX channels still come from the
// real receiver, so the pilot keeps the arm switch and the mode switch that hands the sticks
// to the network.
constexpr const char* kBetaflightGlue =
    R"(/* neatpilot network as an RX provider for Betaflight (see neatpilot's README, "Export").
 *
 * Copy PREFIX_net.c/.h and this file into src/main/rx/, add them to the build (src/main/
 * rx/rx.mk or the target's SRC list), and call neatpilotRxInit() from rxInit() in rx/rx.c
 * for a new case RX_PROVIDER_NEATPILOT (add it to rxProvider_t in rx/rx.h). AUX channels keep
 * coming from the real receiver through neatpilotSetPilotChannels(); the network's sticks
 * replace throttle, yaw, pitch and roll only while AUX2 (channel 6) is high, and only while
 * its inputs are fresh.
 */
#include <stdbool.h>
#include <stdint.h>

#include "platform.h"
#include "common/maths.h"
#include "drivers/time.h"
#include "rx/rx.h"
#include "sensors/acceleration.h"
#include "sensors/gyro.h"
#include "PREFIX_net.h"

#define NEATPILOT_CHANNELS 8
#define NEATPILOT_STALE_US 20000 /* inputs older than this: fall back to the pilot's sticks */

static PREFIX_state netState;
static uint16_t pilotChannels[NEATPILOT_CHANNELS] = {1500, 1500, 1000, 1500, 1000, 1000, 1000, 1000};
static uint16_t outChannels[NEATPILOT_CHANNELS];
static timeUs_t lastInputUs;
static bool netActive;

/* the receiver's channels (AETR), from the provider that still reads the real radio */
void neatpilotSetPilotChannels(const uint16_t *channels, int count)
{
    for (int i = 0; i < count && i < NEATPILOT_CHANNELS; i++) pilotChannels[i] = channels[i];
}

/* call at the network's rate (e.g. from the RX task) */
void neatpilotUpdate(void)
{
    const bool wanted = pilotChannels[5] > 1700; /* AUX2: hand the sticks to the network */
    if (wanted && !netActive) PREFIX_reset(&netState);
    netActive = wanted;
    int16_t in[6];
    /* milli-g and deg/s * 16, body axes as neatpilot's MSP_SIMULATOR frame carries them */
    for (int axis = 0; axis < 3; axis++) {
        in[axis] = (int16_t)constrain(lrintf(acc.accADC.v[axis] * 1000.0f / acc.dev.acc_1G), -32767, 32767);
        in[3 + axis] = (int16_t)constrain(lrintf(gyro.gyroADCf[axis] * 16.0f), -32767, 32767);
    }
    int16_t rc[4];
    PREFIX_step(&netState, in, rc);
    lastInputUs = micros();
    for (int i = 0; i < NEATPILOT_CHANNELS; i++) outChannels[i] = pilotChannels[i];
    if (netActive) {
        outChannels[0] = constrain(rc[3], PWM_RANGE_MIN, PWM_RANGE_MAX); /* roll */
        outChannels[1] = constrain(rc[2], PWM_RANGE_MIN, PWM_RANGE_MAX); /* pitch */
        outChannels[2] = constrain(rc[0], PWM_RANGE_MIN, PWM_RANGE_MAX); /* throttle */
        outChannels[3] = constrain(rc[1], PWM_RANGE_MIN, PWM_RANGE_MAX); /* yaw */
    }
}

static float neatpilotReadRaw(const rxRuntimeState_t *rxRuntimeState, uint8_t chan)
{
    UNUSED(rxRuntimeState);
    if (chan >= NEATPILOT_CHANNELS) return 0;
    /* stale network output: the pilot's own sticks */
    if (netActive && cmpTimeUs(micros(), lastInputUs) > NEATPILOT_STALE_US) return pilotChannels[chan];
    return outChannels[chan];
}

static uint8_t neatpilotFrameStatus(rxRuntimeState_t *rxRuntimeState)
{
    UNUSED(rxRuntimeState);
    return RX_FRAME_COMPLETE;
}

void neatpilotRxInit(rxRuntimeState_t *rxRuntimeState)
{
    PREFIX_reset(&netState);
    rxRuntimeState->channelCount = NEATPILOT_CHANNELS;
    rxRuntimeState->rcReadRawFn = neatpilotReadRaw;
    rxRuntimeState->rcFrameStatusFn = neatpilotFrameStatus;
}
)";

// INAV: the same idea through rx/sim.c's interface (USE_RX_SIM, receiver type SIM).
constexpr const char* kInavGlue =
    R"(/* neatpilot network feeding INAV's RX_SIM receiver (see neatpilot's README, "Export").
 *
 * Build INAV with USE_RX_SIM, copy PREFIX_net.c/.h and this file into src/main/rx/, add them to
 * the build, set receiver_type = SIM, and call neatpilotInavUpdate() at the network's rate
 * (for example from the RX task). The pilot's real channels come in through
 * neatpilotInavSetPilotChannels(); the network drives the sticks only while AUX2 is high and
 * its inputs are fresh, and every value is clamped to 1000..2000 us.
 */
#include <stdbool.h>
#include <stdint.h>

#include "platform.h"
#include "common/maths.h"
#include "drivers/time.h"
#include "rx/rx.h"
#include "rx/sim.h"
#include "sensors/acceleration.h"
#include "sensors/gyro.h"
#include "PREFIX_net.h"

#define NEATPILOT_CHANNELS 8
#define NEATPILOT_STALE_US 20000

static PREFIX_state netState;
static uint16_t pilotChannels[NEATPILOT_CHANNELS] = {1500, 1500, 1000, 1500, 1000, 1000, 1000, 1000};
static bool netActive;
static timeUs_t lastStepUs;

void neatpilotInavSetPilotChannels(const uint16_t *channels, int count)
{
    for (int i = 0; i < count && i < NEATPILOT_CHANNELS; i++) pilotChannels[i] = channels[i];
}

void neatpilotInavUpdate(void)
{
    uint16_t out[NEATPILOT_CHANNELS];
    const bool wanted = pilotChannels[5] > 1700;
    if (wanted && !netActive) PREFIX_reset(&netState);
    netActive = wanted;
    for (int i = 0; i < NEATPILOT_CHANNELS; i++) out[i] = pilotChannels[i];
    const timeUs_t now = micros();
    if (netActive && cmpTimeUs(now, lastStepUs) < NEATPILOT_STALE_US * 10) {
        int16_t in[6];
        for (int axis = 0; axis < 3; axis++) {
            /* INAV: acc.accADCf in g, gyro.gyroADCf in deg/s */
            in[axis] = (int16_t)constrain(lrintf(acc.accADCf[axis] * 1000.0f), -32767, 32767);
            in[3 + axis] = (int16_t)constrain(lrintf(gyro.gyroADCf[axis] * 16.0f), -32767, 32767);
        }
        int16_t rc[4];
        PREFIX_step(&netState, in, rc);
        out[0] = constrain(rc[3], 1000, 2000); /* roll */
        out[1] = constrain(rc[2], 1000, 2000); /* pitch */
        out[2] = constrain(rc[0], 1000, 2000); /* throttle */
        out[3] = constrain(rc[1], 1000, 2000); /* yaw */
    }
    lastStepUs = now;
    rxSimSetChannelValue(out, NEATPILOT_CHANNELS);
}
)";

// a minimal bare-metal image for QEMU's mps2-an386 (Cortex-M4): vector table, FPU on, .data
// and .bss set up, semihosting for printf and the exit status, SysTick for timing
constexpr const char* kStartup =
    R"(/* neatpilot export check: bare-metal start for QEMU mps2-an386 (Cortex-M4). */
#include <stdint.h>
#include <stdlib.h>

extern int main(void);
extern void initialise_monitor_handles(void);
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;

#define SYST_CSR (*(volatile uint32_t *)0xE000E010)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018)
#define CPACR (*(volatile uint32_t *)0xE000ED88)

unsigned long np_test_ticks(void) { return 0xFFFFFFu - SYST_CVR; }

void Reset_Handler(void) {
  uint32_t *src = &_sidata, *dst = &_sdata;
  CPACR |= 0xFu << 20; /* the FPU: newlib's startup code may touch it */
  while (dst < &_edata) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  SYST_RVR = 0xFFFFFF;
  SYST_CVR = 0;
  SYST_CSR = 5; /* enabled, processor clock */
  initialise_monitor_handles();
  exit(main());
}

/* newlib's exit() runs these; a bare image has nothing to construct or destroy */
void _init(void) {}
void _fini(void) {}

static void Default_Handler(void) { for (;;) {} }

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Default_Handler, Default_Handler};
)";

constexpr const char* kLinkScript =
    R"(/* QEMU mps2-an386: code at 0 (4 MB), RAM at 0x20000000 (4 MB) */
MEMORY { FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
         RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M }
_estack = ORIGIN(RAM) + LENGTH(RAM);
SECTIONS {
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.rodata*) KEEP(*(.init)) KEEP(*(.fini)) } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { _sdata = .; *(.data*) _edata = .; } > RAM AT > FLASH
  .bss : { _sbss = .; *(.bss*) *(COMMON) _ebss = .; } > RAM
  end = .;
}
)";

std::string withPrefix(std::string text, const std::string& prefix) {
  for (std::size_t at = text.find("PREFIX"); at != std::string::npos;
       at = text.find("PREFIX", at + prefix.size())) {
    text.replace(at, 6, prefix);
  }
  return text;
}

}  // namespace

void writeFirmwareGlue(const std::string& dir, const std::string& prefix) {
  std::ofstream(fs::path(dir) / "betaflight_rx_neatpilot.c") << withPrefix(kBetaflightGlue, prefix);
  std::ofstream(fs::path(dir) / "inav_rx_neatpilot.c") << withPrefix(kInavGlue, prefix);
}

CortexM4Result checkCortexM4(const std::string& dir, const std::string& prefix) {
  CortexM4Result r;
  if (!onPath("arm-none-eabi-gcc") || !onPath("arm-none-eabi-size")) {
    r.skipped_why = "arm-none-eabi-gcc not installed";
    return r;
  }
  if (!onPath("qemu-system-arm")) {
    r.skipped_why = "qemu-system-arm not installed";
    return r;
  }
  const fs::path d = fs::path(dir) / "cortex-m4";
  fs::create_directories(d);
  std::ofstream(d / "startup.c") << kStartup;
  std::ofstream(d / "link.ld") << kLinkScript;
  std::vector<std::string> flags = strictCFlags();
  flags.insert(flags.end(), {"-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16",
                             "-Os", "-ffunction-sections", "-fdata-sections"});
  const std::string net_c = (fs::path(dir) / (prefix + "_net.c")).string();
  const std::string net_o = (d / (prefix + "_net.o")).string();
  const std::string elf = (d / (prefix + "_net_test.elf")).string();
  std::string log;
  auto run = [&](std::vector<std::string> argv, double timeout_s = 300) {
    const int rc = runProgram(argv, log, timeout_s);
    r.log += "$";
    for (const auto& a : argv) r.log += " " + a;
    r.log += "\n" + log;
    return rc;
  };
  std::vector<std::string> compile_net{"arm-none-eabi-gcc"};
  compile_net.insert(compile_net.end(), flags.begin(), flags.end());
  compile_net.insert(compile_net.end(), {"-c", net_c, "-o", net_o});
  if (run(compile_net) != 0) {
    throw BuildError("Cortex-M4 build of the network failed:\n" + r.log);
  }
  if (run({"arm-none-eabi-size", "-A", net_o}) != 0) throw BuildError(r.log);
  {
    std::istringstream in(log);
    // rows of `size -A`: section name, size, address
    for (std::string line; std::getline(in, line);) {
      std::istringstream row(line);
      std::string name;
      long size = 0, addr = 0;
      if (!(row >> name >> size >> addr) || name.empty() || name[0] != '.') continue;
      const bool text = name.rfind(".text", 0) == 0 || name.rfind(".rodata", 0) == 0;
      const bool data = name.rfind(".data", 0) == 0;
      const bool bss = name.rfind(".bss", 0) == 0;
      if (text || data) r.flash_bytes += static_cast<int>(size);
      if (data || bss) r.ram_bytes += static_cast<int>(size);
    }
  }
  const std::string test_c = (fs::path(dir) / (prefix + "_net_test.c")).string();
  if (run({"arm-none-eabi-gcc",
           "-std=c99",
           "-Wall",
           "-Wextra",
           "-mcpu=cortex-m4",
           "-mthumb",
           "-mfloat-abi=hard",
           "-mfpu=fpv4-sp-d16",
           "-Os",
           "-DNP_TEST_CYCLES",
           "-I" + dir,
           net_o,
           test_c,
           (d / "startup.c").string(),
           "-nostartfiles",
           "--specs=rdimon.specs",
           "-T",
           (d / "link.ld").string(),
           "-o",
           elf}) != 0) {
    throw BuildError("Cortex-M4 build of the test program failed:\n" + r.log);
  }
  // -icount shift=0: one instruction per virtual ns; SysTick runs at the 25 MHz system clock,
  // so one tick is 40 instructions
  const int rc = run(
      {"qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
       "-icount", "shift=0", "-semihosting-config", "enable=on,target=native", "-kernel", elf},
      60);
  r.ran = true;
  r.bit_identical = rc == 0 && log.find("OK: 0 of") != std::string::npos;
  const auto at = log.find("ticks ");
  if (at != std::string::npos) {
    std::istringstream line(log.substr(at + 6));
    double ticks = 0, steps = 0;
    std::string word;
    if (line >> ticks >> word >> steps && steps > 0) {
      r.instructions_per_step = ticks * 40.0 / steps;
    }
  }
  return r;
}

}  // namespace fwexport
