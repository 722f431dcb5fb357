#include "neatpilot/fwexport/target_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "neatpilot/fwexport/host_build.hpp"
#include "neatpilot/fwexport/run_program.hpp"
#include "neatpilot/fwexport/text_file.hpp"

namespace fwexport {
namespace {

namespace fs = std::filesystem;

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

// the tool runs of one check, each logged as its command line and output
class LoggedRuns {
 public:
  explicit LoggedRuns(std::string& log) : log_(log) {}
  int run(const std::vector<std::string>& argv, double timeout_s = 300) {
    const int rc = runProgram(argv, output, timeout_s);
    log_ += "$";
    for (const auto& a : argv) log_ += " " + a;
    log_ += "\n" + output;
    return rc;
  }
  std::string output;  // of the latest run

 private:
  std::string& log_;
};

// flash (text, rodata, data) and RAM (data, bss) from the rows of `size -A`: section name, size,
// address
void addSectionSizes(const std::string& size_output, CortexM4Result& r) {
  std::istringstream in(size_output);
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

// the test program's verdict and its SysTick count: "OK: 0 of N" and "ticks T per S"
void readTestOutput(int rc, const std::string& output, CortexM4Result& r) {
  r.ran = true;
  r.bit_identical = rc == 0 && output.find("OK: 0 of") != std::string::npos;
  const auto at = output.find("ticks ");
  if (at == std::string::npos) return;
  std::istringstream line(output.substr(at + 6));
  double ticks = 0, steps = 0;
  std::string word;
  // -icount shift=0: one instruction per virtual ns; SysTick runs at the 25 MHz system clock,
  // so one tick is 40 instructions
  if (line >> ticks >> word >> steps && steps > 0) r.instructions_per_step = ticks * 40.0 / steps;
}

const char* missingCortexM4Tool() {
  if (!onPath("arm-none-eabi-gcc") || !onPath("arm-none-eabi-size")) {
    return "arm-none-eabi-gcc not installed";
  }
  if (!onPath("qemu-system-arm")) return "qemu-system-arm not installed";
  return nullptr;
}

}  // namespace

CortexM4Result checkCortexM4(const std::string& dir, const std::string& prefix) {
  CortexM4Result r;
  if (const char* missing = missingCortexM4Tool()) {
    r.skipped_why = missing;
    return r;
  }
  const fs::path d = fs::path(dir) / "cortex-m4";
  fs::create_directories(d);
  writeTextFile((d / "startup.c").string(), kStartup);
  writeTextFile((d / "link.ld").string(), kLinkScript);
  const std::vector<std::string> cpu{"-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                                     "-mfpu=fpv4-sp-d16", "-Os"};
  const std::string net_c = (fs::path(dir) / (prefix + "_net.c")).string();
  const std::string net_o = (d / (prefix + "_net.o")).string();
  const std::string elf = (d / (prefix + "_net_test.elf")).string();
  LoggedRuns tools(r.log);
  std::vector<std::string> compile_net{"arm-none-eabi-gcc"};
  for (const auto& f : strictCFlags()) compile_net.push_back(f);
  compile_net.insert(compile_net.end(), cpu.begin(), cpu.end());
  compile_net.insert(compile_net.end(),
                     {"-ffunction-sections", "-fdata-sections", "-c", net_c, "-o", net_o});
  if (tools.run(compile_net) != 0) {
    throw BuildError("Cortex-M4 build of the network failed:\n" + r.log);
  }
  if (tools.run({"arm-none-eabi-size", "-A", net_o}) != 0) throw BuildError(r.log);
  addSectionSizes(tools.output, r);
  std::vector<std::string> link_test{"arm-none-eabi-gcc", "-std=c99", "-Wall", "-Wextra"};
  link_test.insert(link_test.end(), cpu.begin(), cpu.end());
  link_test.insert(
      link_test.end(),
      {"-DNP_TEST_CYCLES", "-I" + dir, net_o, (fs::path(dir) / (prefix + "_net_test.c")).string(),
       (d / "startup.c").string(), "-nostartfiles", "--specs=rdimon.specs", "-T",
       (d / "link.ld").string(), "-o", elf});
  if (tools.run(link_test) != 0) {
    throw BuildError("Cortex-M4 build of the test program failed:\n" + r.log);
  }
  const int rc = tools.run(
      {"qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
       "-icount", "shift=0", "-semihosting-config", "enable=on,target=native", "-kernel", elf},
      60);
  readTestOutput(rc, tools.output, r);
  return r;
}

}  // namespace fwexport
