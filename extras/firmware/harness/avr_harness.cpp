#include "avr_harness.h"

#include <fnmatch.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cxxabi.h>
#include <fstream>
#include <iterator>

#include <avr_adc.h>
#include <avr_eeprom.h>
#include <avr_ioport.h>
#include <avr_twi.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_core.h>
#include <sim_cycle_timers.h>
#include <sim_elf.h>
#include <sim_io.h>
#include <sim_time.h>
#include <sim_irq.h>

namespace firmware {

namespace {

// simavr's default logger prints load messages even when asked to be quiet; keep only errors.
uint32_t gSimavrErrors = 0;
void quietLogger(avr_t*, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) return;
  ++gSimavrErrors;
  fputs("simavr: ", stderr);
  vfprintf(stderr, format, ap);
}

// The default sleep callback usleep()s in real time; the harness runs as fast as it can.
void noSleep(avr_t*, avr_cycle_count_t) {}

uint32_t twiMsg(uint8_t msg, uint8_t addr, uint8_t data) {
  avr_twi_msg_irq_t m;
  m.u.v = 0;
  m.u.twi.msg = msg;
  m.u.twi.addr = addr;
  m.u.twi.data = data;
  return m.u.v;
}

void uartCb(avr_irq_t*, uint32_t value, void* p) { static_cast<AvrHarness*>(p)->onUartByte(uint8_t(value)); }
void adcCb(avr_irq_t*, uint32_t value, void* p) { static_cast<AvrHarness*>(p)->onAdcTrigger(value); }
void twiCb(avr_irq_t*, uint32_t value, void* p) { static_cast<AvrHarness*>(p)->onTwi(value); }
avr_cycle_count_t tickCb(avr_t*, avr_cycle_count_t when, void* p) {
  return static_cast<AvrHarness*>(p)->onTick(when);
}

}  // namespace

const char* RunResult::endName() const {
  switch (end) {
    case End::TimeLimit: return "time-limit";
    case End::Marker: return "marker";
    case End::Crashed: return "crashed";
    case End::Done: return "stopped";
  }
  return "?";
}

// One watched Arduino pin (servo output, profiling output or driven input).
struct AvrHarness::PinWatch {
  AvrHarness* self = nullptr;
  uint8_t pin = 0;
  bool servo = false, profile = false, step = false;
  int level = 0;
  bool sawRise = false;
  bool active = false;               // pulses are arriving (servoPulse sent, servoStop not yet)
  uint64_t riseCycle = 0, lastRiseCycle = 0, lastFallCycle = 0;
  uint64_t twiAtRise = 0, missingAtRise = 0, stepsAtRise = 0;
  avr_irq_t* irq = nullptr;
};

AvrHarness::AvrHarness(sim::Board& board, const HarnessOptions& opt) : board_(board), opt_(opt) {}

AvrHarness::~AvrHarness() {
  if (avr_) avr_terminate(avr_);
  for (auto* w : watches_) delete w;
}

long AvrHarness::symbolAddress(const std::string& name) const {
  for (const auto& s : symbolList_)
    if (s.first == name) return s.second;
  for (const auto& s : symbolList_) {
    int status = 0;
    char* d = abi::__cxa_demangle(s.first.c_str(), nullptr, nullptr, &status);
    std::string dm = (status == 0 && d) ? d : s.first;
    free(d);
    if (dm == name || (dm.size() > name.size() && dm.compare(0, name.size(), name) == 0 && dm[name.size()] == '('))
      return s.second;
    if (name.find('*') != std::string::npos && fnmatch(name.c_str(), dm.c_str(), 0) == 0) return s.second;
  }
  return -1;
}

// A function is entered when the PC reaches its first instruction, and has returned once the stack
// pointer rises above its value at entry (the return address popped). Interrupts taken meanwhile
// count as part of the call: they are CPU time the call did not get.
void AvrHarness::checkSymbols() {
  for (auto& w : symbolWatches_) {
    if (!w.inside) {
      if (avr_->pc != w.addr) continue;
      if (w.name == opt_.stepSymbol) ++stepEntries_;
      w.inside = true;
      w.entrySp = _avr_sp_get(avr_);
      w.entryCycle = avr_->cycle;
      w.entryTwi = twiBusyNow();
      w.entryMissing = res_.twiMissingCycles;
    } else if (_avr_sp_get(avr_) > w.entrySp) {
      w.inside = false;
      ProfileStats& ps = res_.symbolProfiles[w.name];
      ps.highCycles.push_back(avr_->cycle - w.entryCycle);
      ps.twiCycles.push_back(twiBusyNow() - w.entryTwi);
      ps.twiMissingCycles.push_back(res_.twiMissingCycles - w.entryMissing);
      ps.riseCycles.push_back(w.entryCycle);
      ps.stepped.push_back(0);
    }
  }
}

uint64_t AvrHarness::usNow() const { return avr_->cycle / (avr_->frequency / 1000000u); }

void AvrHarness::advanceWorld() {
  uint64_t now = usNow();
  if (now > lastAdvanceUs_) {
    board_.advanceTo(now);
    lastAdvanceUs_ = now;
  }
}

uint64_t AvrHarness::twiBusyNow() const {
  return res_.twiBusyCycles + (twiActive_ ? avr_->cycle - twiStartCycle_ : 0);
}

bool AvrHarness::load() {
  avr_global_logger_set(quietLogger);
  static elf_firmware_t fw;  // large; one harness per process
  memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(opt_.elf.c_str(), &fw) != 0) {
    fprintf(stderr, "harness: cannot read ELF %s\n", opt_.elf.c_str());
    return false;
  }
  snprintf(fw.mmcu, sizeof fw.mmcu, "%s", mcuName(opt_.board));
  fw.frequency = 16000000;
  fw.vcc = fw.avcc = fw.aref = 5000;  // mV; analogReference(DEFAULT) is AVCC
  avr_ = avr_make_mcu_by_name(fw.mmcu);
  if (!avr_) {
    fprintf(stderr, "harness: simavr does not know %s\n", fw.mmcu);
    return false;
  }
  avr_init(avr_);
  avr_->log = LOG_ERROR;
  avr_->sleep = noSleep;
  avr_load_firmware(avr_, &fw);
  for (uint32_t i = 0; i < fw.symbolcount; ++i)
    if (fw.symbol[i]) symbolList_.emplace_back(fw.symbol[i]->symbol, long(fw.symbol[i]->addr));

  // EEPROM preload (after the ELF's own .eeprom section, which the file overrides).
  if (!opt_.eepromFile.empty()) {
    std::ifstream f(opt_.eepromFile, std::ios::binary);
    if (f) {
      std::vector<uint8_t> buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      buf.resize(std::min<size_t>(buf.size(), avr_->e2end + 1));
      if (!buf.empty()) {
        avr_eeprom_desc_t d{buf.data(), 0, uint32_t(buf.size())};
        avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &d);
      }
    }
  }

  // UART0: no console printing by simavr, no real-time sleeping while the firmware polls.
  uint32_t flags = 0;
  avr_ioctl(avr_, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~uint32_t(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), uartCb, this);

  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER), adcCb, this);

  // Pins.
  auto watch = [&](uint8_t pin) -> PinWatch* {
    for (auto* w : watches_)
      if (w->pin == pin) return w;
    AvrPin ap = avrPin(opt_.board, pin);
    if (!ap.valid()) {
      fprintf(stderr, "harness: %s has no pin %u\n", boardName(opt_.board), pin);
      return nullptr;
    }
    auto* w = new PinWatch;
    w->self = this;
    w->pin = pin;
    w->irq = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(ap.port), ap.bit);
    if (!w->irq) {
      fprintf(stderr, "harness: no IRQ for port %c bit %u\n", ap.port, ap.bit);
      delete w;
      return nullptr;
    }
    watches_.push_back(w);
    return w;
  };
  for (uint8_t pin : opt_.servoPins) {
    PinWatch* w = watch(pin);
    if (!w) return false;
    w->servo = true;
    res_.pulses[pin];
  }
  for (uint8_t pin : opt_.profilePins) {
    PinWatch* w = watch(pin);
    if (!w) return false;
    w->profile = true;
    res_.profiles[pin];
  }
  if (opt_.stepPin >= 0) {
    PinWatch* w = watch(uint8_t(opt_.stepPin));
    if (!w) return false;
    w->step = true;
  }
  for (auto* w : watches_)
    avr_irq_register_notify(
        w->irq,
        [](avr_irq_t*, uint32_t value, void* p) {
          auto* pw = static_cast<PinWatch*>(p);
          pw->self->onPinEdge(pw->pin, value);
        },
        w);
  for (uint8_t pin : opt_.inputPins) {
    AvrPin ap = avrPin(opt_.board, pin);
    if (!ap.valid()) {
      fprintf(stderr, "harness: %s has no pin %u\n", boardName(opt_.board), pin);
      return false;
    }
    inputLevels_[pin] = -1;
  }
  driveInputs(true);

  // TWI slave: one pair of IRQs answers for every address on the bus.
  static const char* names[2] = {"twi.slave.out", "twi.slave.in"};
  twiIrqs_ = avr_alloc_irq(&avr_->irq_pool, 0, 2, names);
  avr_irq_register_notify(twiIrqs_ + 1, twiCb, this);
  avr_connect_irq(avr_io_getirq(avr_, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), twiIrqs_ + 1);
  avr_connect_irq(twiIrqs_ + 0, avr_io_getirq(avr_, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));

  std::vector<std::string> watched = opt_.profileSymbols;
  if (!opt_.stepSymbol.empty() &&
      std::find(watched.begin(), watched.end(), opt_.stepSymbol) == watched.end())
    watched.push_back(opt_.stepSymbol);
  for (const auto& name : watched) {
    long a = symbolAddress(name);
    if (a < 0) {
      fprintf(stderr, "harness: no function '%s' in %s (inlined? see avr-nm -C)\n", name.c_str(), opt_.elf.c_str());
      return false;
    }
    SymbolWatch w;
    w.name = name;
    w.addr = uint32_t(a);
    symbolWatches_.push_back(w);
    res_.symbolProfiles[name];
  }

  if (opt_.pcProfile) {
    pcCycles_.assign((avr_->flashend + 1) / 2, 0);
    if (opt_.stepPin >= 0) pcStepCycles_.assign((avr_->flashend + 1) / 2, 0);
  }
  avr_cycle_timer_register_usec(avr_, opt_.tickUs, tickCb, this);
  nextSendUs_ = uint64_t(opt_.sendAtS * 1e6);
  return true;
}

void AvrHarness::onUartByte(uint8_t b) {
  if (b == '\r') return;
  if (b != '\n') {
    line_.push_back(char(b));
    return;
  }
  ++res_.uartLines;
  if (opt_.echoUart) {
    fprintf(stdout, "%s%s\n", opt_.uartPrefix.c_str(), line_.c_str());
    fflush(stdout);
  }
  board_.serialWrite(line_.data(), line_.size());
  board_.serialWrite("\n", 1);
  if (!opt_.until.empty() && line_.find(opt_.until) != std::string::npos) markerSeen_ = true;
  line_.clear();
}

void AvrHarness::onAdcTrigger(uint32_t muxValue) {
  union {
    avr_adc_mux_t mux;
    uint32_t v;
  } u;
  memset(&u, 0, sizeof u);
  u.v = muxValue;
  if (u.mux.kind != ADC_MUX_SINGLE) return;
  advanceWorld();
  uint8_t ch = uint8_t(u.mux.src);
  uint32_t count = std::min<uint32_t>(board_.analogRead(ch), 1023);
  // simavr converts with floor(mV * 1023 / 5000); the smallest mV giving `count` reads back exactly.
  uint32_t mv = (count * 5000u + 1022u) / 1023u;
  ++res_.adcConversions;
  avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + ch), mv);
}

void AvrHarness::onPinEdge(uint8_t arduinoPin, uint32_t value) {
  PinWatch* w = nullptr;
  for (auto* x : watches_)
    if (x->pin == arduinoPin) w = x;
  if (!w) return;
  int level = int(value & 1);
  if (level == w->level) return;
  w->level = level;
  uint64_t c = avr_->cycle;
  const double cyclesPerUs = avr_->frequency / 1e6;
  if (w->profile) profileHigh_ += level ? 1 : -1;
  if (w->profile && opt_.pcProfile && opt_.stepPin >= 0) {
    if (level) {
      flushPcPending(false);
    } else {
      flushPcPending(false);
      pcPending_.swap(pcCurrent_);
    }
  }
  if (w->step && level && opt_.pcProfile) flushPcPending(true);
  if (w->step && level)
    for (auto& p : res_.profiles)
      if (!p.second.stepped.empty()) p.second.stepped.back() = 1;
  if (level) {
    if (w->servo && w->sawRise) res_.pulses[arduinoPin].lastPeriodUs = (c - w->riseCycle) / cyclesPerUs;
    w->riseCycle = c;
    w->sawRise = true;
    w->twiAtRise = twiBusyNow();
    w->missingAtRise = res_.twiMissingCycles;
    w->stepsAtRise = stepEntries_;
    return;
  }
  if (!w->sawRise) return;
  uint64_t high = c - w->riseCycle;
  if (w->profile) {
    ProfileStats& ps = res_.profiles[arduinoPin];
    ps.highCycles.push_back(high);
    ps.twiCycles.push_back(twiBusyNow() - w->twiAtRise);
    ps.twiMissingCycles.push_back(res_.twiMissingCycles - w->missingAtRise);
    ps.riseCycles.push_back(w->riseCycle);
    ps.stepped.push_back(stepEntries_ != w->stepsAtRise ? 1 : 0);
  }
  if (w->servo) {
    double us = high / cyclesPerUs;
    PulseStats& st = res_.pulses[arduinoPin];
    if (us < opt_.servoMinUs) {
      ++st.runts;
      if (!opt_.pulsesCsv.empty()) res_.pulseLog.push_back({w->riseCycle, arduinoPin, us});
      return;
    }
    if (st.count == 0 || us < st.minUs) st.minUs = us;
    if (st.count == 0 || us > st.maxUs) st.maxUs = us;
    ++st.count;
    st.sumUs += us;
    st.lastUs = us;
    ++st.widthsUs[lround(us)];
    if (!opt_.pulsesCsv.empty()) res_.pulseLog.push_back({w->riseCycle, arduinoPin, us});
    advanceWorld();
    board_.servoPulse(arduinoPin, uint16_t(lround(us)));
    w->active = true;
    w->lastFallCycle = c;
  }
}

void AvrHarness::onTwi(uint32_t msgValue) {
  avr_twi_msg_irq_t m;
  m.u.v = msgValue;
  uint8_t msg = m.u.twi.msg, addr = m.u.twi.addr, data = m.u.twi.data;
  avr_irq_t* reply = twiIrqs_ + 0;
  // One SCL period in CPU cycles: F_CPU / SCL = 16 + 2 * TWBR * 4^TWPS (TWBR 0xB8, TWSR 0xB9 on
  // both MCUs).
  const uint64_t bitCycles = 16u + 2u * avr_->data[0xB8] * (1u << (2u * (avr_->data[0xB9] & 3u)));
  if (msg & TWI_COND_STOP) {
    ++res_.twiStops;
    res_.twiMissingCycles += bitCycles;
    if (twiActive_) res_.twiBusyCycles += avr_->cycle - twiStartCycle_;
    twiActive_ = false;
    twiDev_ = nullptr;
  }
  if (msg & TWI_COND_START) {
    ++res_.twiStarts;
    res_.twiMissingCycles += bitCycles * ((addr & 1) ? 1u : 10u);
    if (!twiActive_) {
      twiActive_ = true;
      twiStartCycle_ = avr_->cycle;
    }
    advanceWorld();
    twiDev_ = board_.i2c().device(uint8_t(addr >> 1));
    twiRead_ = (addr & 1) != 0;
    twiFirstWrite_ = !twiRead_;
    if (twiDev_) {
      avr_raise_irq(reply, twiMsg(TWI_COND_ACK, addr, 1));
    } else {
      ++res_.twiNacks;  // no reply: the master sees a NACK
    }
    return;
  }
  if ((msg & TWI_COND_WRITE) && twiDev_ && !twiRead_) {
    ++res_.twiWrites;
    if (twiFirstWrite_) {
      twiDev_->selectRegister(data);
      twiFirstWrite_ = false;
    } else {
      twiDev_->writeByte(data);
    }
    avr_raise_irq(reply, twiMsg(TWI_COND_ACK, addr, 1));
    return;
  }
  if ((msg & TWI_COND_READ) && twiDev_ && twiRead_) {
    ++res_.twiReads;
    avr_raise_irq(reply, twiMsg(TWI_COND_READ, addr, twiDev_->readByte()));
  }
}

uint64_t AvrHarness::onTick(uint64_t when) {
  advanceWorld();
  if (opt_.onTick) opt_.onTick(usNow());
  const uint64_t c = avr_->cycle;
  for (auto* w : watches_) {
    if (!w->servo || !w->active) continue;
    double periodUs = res_.pulses[w->pin].lastPeriodUs;
    if (periodUs < 5000 || periodUs > 40000) periodUs = 20000;  // none measured yet, or a restart
    const uint64_t stopAfter = uint64_t(opt_.servoTimeoutFrames * periodUs * (avr_->frequency / 1e6));
    if (c - w->riseCycle > stopAfter) {  // riseCycle: the latest rising edge
      w->active = false;
      ++res_.pulses[w->pin].stops;
      board_.servoStop(w->pin);
    }
  }
  driveInputs(false);
  uint64_t now = usNow();
  if (now >= nextSendUs_) {
    int b = -1;
    if (sendPos_ < opt_.sendText.size())
      b = uint8_t(opt_.sendText[sendPos_++]);
    else
      b = board_.serialRead();
    if (b >= 0) {
      avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), uint32_t(b));
      nextSendUs_ = now + 1000;  // one byte per ms: slower than any baud rate the sketches use
    }
  }
  return when + avr_usec_to_cycles(avr_, opt_.tickUs);
}

// An input is driven as simavr's "external pull" of its port (which wins over the internal pull-up
// when the firmware writes PORT) and, for an immediate PIN update, by raising the pin's IRQ.
void AvrHarness::driveInputs(bool force) {
  for (auto& in : inputLevels_) {
    int level = board_.digitalRead(in.first) ? 1 : 0;
    if (level == in.second && !force) continue;
    in.second = level;
    AvrPin ap = avrPin(opt_.board, in.first);
    ExternalPull& ext = externalPulls_[ap.port];
    ext.mask = uint8_t(ext.mask | (1u << ap.bit));
    ext.value = uint8_t(level ? (ext.value | (1u << ap.bit)) : (ext.value & ~(1u << ap.bit)));
    avr_ioport_external_t e;
    memset(&e, 0, sizeof e);
    e.name = uint8_t(ap.port);
    e.mask = ext.mask;
    e.value = ext.value;
    avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL(ap.port), &e);
    avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(ap.port), ap.bit), uint32_t(level));
  }
}

void AvrHarness::flushPcPending(bool step) {
  std::vector<uint64_t>& h = step ? pcStepCycles_ : pcCycles_;
  for (const auto& e : pcPending_) h[e.first] += e.second;
  if (step)  // a step interval counts in the whole-run profile too
    for (const auto& e : pcPending_) pcCycles_[e.first] += e.second;
  pcPending_.clear();
}

// Each PC is charged to the nearest function symbol at or below it.
void AvrHarness::buildPcProfile() {
  flushPcPending(false);
  for (const auto& e : pcCurrent_) pcCycles_[e.first] += e.second;
  pcCurrent_.clear();
  std::vector<std::pair<long, std::string>> fns;
  for (const auto& sym : symbolList_)
    if (sym.second >= 0 && sym.second <= long(avr_->flashend) && !sym.first.empty() && sym.first[0] != '.' &&
        !(sym.first.size() > 4 && sym.first.compare(0, 2, "__") == 0 &&
          sym.first.compare(sym.first.size() - 2, 2, "__") == 0))  // linker constants (__DATA_REGION_LENGTH__)
      fns.emplace_back(sym.second, sym.first);
  std::sort(fns.begin(), fns.end());
  auto build = [&](const std::vector<uint64_t>& hist, std::vector<std::pair<std::string, uint64_t>>* out,
                   uint64_t* total) {
    std::map<std::string, uint64_t> byName;
    for (size_t w = 0; w < hist.size(); ++w) {
      if (!hist[w]) continue;
      *total += hist[w];
      long pc = long(w * 2);
      auto it = std::upper_bound(fns.begin(), fns.end(), std::make_pair(pc, std::string("\xff")));
      std::string name = it == fns.begin() ? "?" : std::prev(it)->second;
      int status = 0;
      char* d = abi::__cxa_demangle(name.c_str(), nullptr, nullptr, &status);
      if (status == 0 && d) name = d;
      free(d);
      byName[name] += hist[w];
    }
    out->assign(byName.begin(), byName.end());
    std::sort(out->begin(), out->end(),
              [](const std::pair<std::string, uint64_t>& a, const std::pair<std::string, uint64_t>& b) {
                return a.second > b.second;
              });
  };
  build(pcCycles_, &res_.pcProfile, &res_.pcProfileCycles);
  if (!pcStepCycles_.empty()) build(pcStepCycles_, &res_.pcProfileSteps, &res_.pcProfileStepCycles);
}

void AvrHarness::saveEeprom() {
  const uint32_t n = avr_->e2end + 1;
  std::vector<uint8_t> buf(n, 0xFF);
  avr_eeprom_desc_t d{buf.data(), 0, n};
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_GET, &d);
  if (d.ee && d.ee != buf.data()) memcpy(buf.data(), d.ee, n);
  uint16_t bn = std::min<uint32_t>(board_.eepromSize(), n);
  if (board_.eeprom() && bn) memcpy(board_.eeprom(), buf.data(), bn);
  if (opt_.eepromFile.empty()) return;
  std::ofstream f(opt_.eepromFile, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(n));
  if (!f) fprintf(stderr, "harness: cannot write %s\n", opt_.eepromFile.c_str());
}

RunResult AvrHarness::run() {
  const uint64_t endCycle = uint64_t(opt_.seconds * avr_->frequency);
  // Paint the RAM the stack may grow into (nothing else writes there: no heap in these sketches).
  long heap = -1;  // the end of .data, .bss and .noinit (data symbols carry 0x800000)
  for (const auto& sym : symbolList_)
    if (sym.first == "_end" || (heap < 0 && (sym.first == "__heap_start" || sym.first == "__bss_end")))
      heap = sym.second & 0xFFFF;
  if (heap > 0 && heap <= long(avr_->ramend))
    memset(avr_->data + heap, kStackPaint, size_t(avr_->ramend + 1 - heap));
  auto t0 = std::chrono::steady_clock::now();
  const clock_t c0 = clock();
  gSimavrErrors = 0;
  for (;;) {
    if (opt_.pcProfile) {
      lastPc_ = avr_->pc;
      lastPcCycle_ = avr_->cycle;
    }
    int st = avr_run(avr_);
    if (!symbolWatches_.empty()) checkSymbols();
    // The instruction at lastPc_ (and any interrupt entry it led to) took the cycles just spent.
    if (opt_.pcProfile && (profileHigh_ > 0 || opt_.profilePins.empty()) && (lastPc_ >> 1) < pcCycles_.size()) {
      if (opt_.stepPin >= 0)
        pcCurrent_.emplace_back(lastPc_ >> 1, uint32_t(avr_->cycle - lastPcCycle_));
      else
        pcCycles_[lastPc_ >> 1] += avr_->cycle - lastPcCycle_;
    }
    if (st == cpu_Crashed) {
      res_.end = RunResult::End::Crashed;
      break;
    }
    if (st == cpu_Done) {
      res_.end = RunResult::End::Done;
      break;
    }
    if (markerSeen_) {
      res_.end = RunResult::End::Marker;
      break;
    }
    if (avr_->cycle >= endCycle) {
      res_.end = RunResult::End::TimeLimit;
      break;
    }
  }
  auto t1 = std::chrono::steady_clock::now();
  res_.cpuS = double(clock() - c0) / CLOCKS_PER_SEC;
  if (opt_.pcProfile) buildPcProfile();
  if (!line_.empty() && opt_.echoUart) {
    fprintf(stdout, "%s%s\n", opt_.uartPrefix.c_str(), line_.c_str());
    fflush(stdout);
  }
  advanceWorld();
  if (twiActive_) res_.twiBusyCycles += avr_->cycle - twiStartCycle_, twiActive_ = false;
  saveEeprom();
  res_.cycles = avr_->cycle;
  res_.simulatedS = double(avr_->cycle) / avr_->frequency;
  res_.wallS = std::chrono::duration<double>(t1 - t0).count();
  res_.simavrErrors = gSimavrErrors;
  if (heap > 0 && heap <= long(avr_->ramend)) {
    long low = heap;
    while (low <= long(avr_->ramend) && avr_->data[low] == kStackPaint) ++low;
    res_.stackRoomBytes = uint32_t(avr_->ramend + 1 - heap);
    res_.stackPeakBytes = uint32_t(avr_->ramend + 1 - low);
  }
  if (!opt_.pulsesCsv.empty()) {
    FILE* f = fopen(opt_.pulsesCsv.c_str(), "w");
    if (f) {
      fprintf(f, "time_s,pin,width_us\n");
      for (const auto& p : res_.pulseLog)
        fprintf(f, "%.7f,%u,%.4f\n", double(p.riseCycle) / avr_->frequency, p.pin, p.widthUs);
      fclose(f);
    } else {
      fprintf(stderr, "harness: cannot write %s\n", opt_.pulsesCsv.c_str());
    }
  }
  return res_;
}

}  // namespace firmware
