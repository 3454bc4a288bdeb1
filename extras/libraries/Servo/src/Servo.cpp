// Servo test shim: timer-driven pulses, one servo after another (see Servo.h for the timer cost).
//
// The timer runs free in normal mode with prescaler 8. Each compare-A interrupt ends the pulse of
// the current channel and starts the next one, then moves the compare point on by exactly the new
// pulse width, counted from the previous compare point rather than from the counter, so interrupt
// latency never accumulates: a pulse is as long as the distance between two compare points, minus
// the fixed number of cycles by which the rising pin write comes later in the handler than the
// falling one (kTrim, kGapPathTrim add them back). After the last channel the compare point moves
// to the end of the 20 ms frame, so frames start exactly REFRESH_INTERVAL apart.
//
// Measured in simavr (Debian avr-gcc 5.4, Uno and Mega alike): writeMicroseconds(1700) gives
// 1699.8 us, 1300 gives 1299.8 us, frames 20000.0 us. While millis() and Serial interrupts run,
// about 1 pulse in 20 is off by up to 7 us (the handler waited for another interrupt).
#if defined(ARDUINO_ARCH_AVR)

#include <Arduino.h>
#include <avr/interrupt.h>

#include "Servo.h"

#if defined(__AVR_ATmega2560__) || defined(__AVR_ATmega1280__)
#define SERVO_TCCRA TCCR5A
#define SERVO_TCCRB TCCR5B
#define SERVO_TCNT TCNT5
#define SERVO_OCR OCR5A
#define SERVO_TIMSK TIMSK5
#define SERVO_TIFR TIFR5
#define SERVO_OCIE OCIE5A
#define SERVO_OCF OCF5A
#define SERVO_CS_DIV8 CS51
#define SERVO_VECT TIMER5_COMPA_vect
#elif defined(TIMSK1) && defined(OCR1A)
#define SERVO_TCCRA TCCR1A
#define SERVO_TCCRB TCCR1B
#define SERVO_TCNT TCNT1
#define SERVO_OCR OCR1A
#define SERVO_TIMSK TIMSK1
#define SERVO_TIFR TIFR1
#define SERVO_OCIE OCIE1A
#define SERVO_OCF OCF1A
#define SERVO_CS_DIV8 CS11
#define SERVO_VECT TIMER1_COMPA_vect
#else
#error "Servo shim: this AVR has no Timer1 with TIMSK1; add its timer registers here"
#endif

namespace {

// Timer ticks for a time in microseconds at prescaler 8 (2 ticks per us at 16 MHz).
// At a whole number of MHz divisible by 8 (16 MHz: 2 ticks per us) that is one 16-bit multiply;
// the general 32-bit form divides on every writeMicroseconds() (~600 cycles, 7 % of a control step).
inline uint16_t usToTicks(uint16_t us) {
#if F_CPU % 8000000UL == 0
  return uint16_t(us * uint16_t(F_CPU / 8000000UL));
#else
  return uint16_t(uint32_t(us) * (F_CPU / 100000UL) / 80UL);
#endif
}
inline uint16_t ticksToUs(uint16_t ticks) {
  return uint16_t((uint32_t(ticks) * 80UL + (F_CPU / 200000UL)) / (F_CPU / 100000UL));
}

// A pulse rises late in one handler run and falls early in the next, so it comes out shorter than
// the distance between the two compare points by the cycles between the two pin writes; kTrim
// (timer ticks, 8 cycles each) adds them back. Measured in simavr on the Uno and the Mega.
const uint16_t kTrim = 3;
// The first pulse of a frame rises in the handler run that ends the idle gap, which reaches its pin
// write sooner than a run that first ends another pulse: its step is shorter by this many ticks.
const uint16_t kGapPathTrim = 2;
const uint16_t kFrameTicks = usToTicks(REFRESH_INTERVAL);
// The shortest time the handler schedules ahead of the counter (about 50 us), so a late interrupt
// never sets a compare point that has already passed (that would stretch a pulse to a timer wrap).
const uint16_t kMinAheadTicks = usToTicks(50);
const uint16_t kLateMarginTicks = usToTicks(4);
const uint8_t kGap = 0xFF;  // `current` while the idle part of the frame runs

// Detached channels write their pin here, so the handler takes the same time for every channel.
volatile uint8_t unusedPort = 0;

struct Channel {
  volatile uint8_t* port;  // output register while attached, &unusedPort otherwise
  uint8_t mask;
  uint16_t ticks;          // pulse width plus kTrim, in timer ticks
};

Channel channels[MAX_SERVOS];
uint8_t channelCount = 0;
volatile uint8_t current = kGap;  // channel whose pulse ends at the next compare, or kGap
uint16_t frameStart = 0;          // compare point at which the current frame began
bool timerRunning = false;

void startTimer() {
  SERVO_TCCRB = 0;  // stop while setting up (the core's init() may have set it for PWM)
  SERVO_TCCRA = 0;  // normal mode, compare outputs disconnected
  SERVO_TCNT = 0;
  current = kGap;
  frameStart = 0;
  SERVO_OCR = kMinAheadTicks;  // first frame starts right away
  SERVO_TIFR = _BV(SERVO_OCF);
  SERVO_TIMSK |= _BV(SERVO_OCIE);
  SERVO_TCCRB = _BV(SERVO_CS_DIV8);
  timerRunning = true;
}

bool anyAttached() {
  for (uint8_t i = 0; i < channelCount; ++i)
    if (channels[i].port != &unusedPort) return true;
  return false;
}

}  // namespace

ISR(SERVO_VECT) {
  const uint16_t at = SERVO_OCR;  // when this interrupt was due
  uint8_t c = current;
  uint16_t trim = 0;
  if (c != kGap) {
    const Channel& ending = channels[c];
    *ending.port &= uint8_t(~ending.mask);
    ++c;
  } else {
    c = 0;
    frameStart = at;
    trim = kGapPathTrim;
  }
  uint16_t step;
  if (c < channelCount) {
    const Channel& starting = channels[c];
    *starting.port |= starting.mask;
    step = uint16_t(starting.ticks - trim);
  } else {
    c = kGap;
    const uint16_t used = uint16_t(at - frameStart);
    step = uint32_t(used) + kMinAheadTicks < kFrameTicks ? uint16_t(kFrameTicks - used) : kMinAheadTicks;
  }
  current = c;
  SERVO_OCR = uint16_t(at + step);
  // Interrupts held off for longer than the step would leave the compare point behind the counter,
  // and the next match would come only after a timer wrap (32 ms): reschedule from now instead.
  const uint16_t late = uint16_t(SERVO_TCNT - at);
  if (uint32_t(late) + kLateMarginTicks >= step) {
    SERVO_OCR = uint16_t(SERVO_TCNT + kMinAheadTicks);
    SERVO_TIFR = _BV(SERVO_OCF);
  }
}

Servo::Servo() : channel_(INVALID_SERVO), pin_(0), minUs_(MIN_PULSE_WIDTH), maxUs_(MAX_PULSE_WIDTH) {
  if (channelCount < MAX_SERVOS) {
    channel_ = channelCount;
    channels[channel_].port = &unusedPort;
    channels[channel_].mask = 0;
    channels[channel_].ticks = usToTicks(DEFAULT_PULSE_WIDTH) + kTrim;
    const uint8_t sreg = SREG;
    cli();
    ++channelCount;  // the handler walks channels [0, channelCount)
    SREG = sreg;
  }
}

uint8_t Servo::attach(int pin) { return attach(pin, MIN_PULSE_WIDTH, MAX_PULSE_WIDTH); }

uint8_t Servo::attach(int pin, int minUs, int maxUs) {
  if (channel_ == INVALID_SERVO) return INVALID_SERVO;
  if (pin < 0 || pin >= NUM_DIGITAL_PINS) return INVALID_SERVO;
  const uint8_t port = digitalPinToPort(pin);
  if (port == NOT_A_PIN) return INVALID_SERVO;
  if (minUs < 1) minUs = 1;
  if (maxUs > 4000) maxUs = 4000;
  if (minUs < maxUs) {
    minUs_ = uint16_t(minUs);
    maxUs_ = uint16_t(maxUs);
  }
  if (attached()) detach();
  pin_ = uint8_t(pin);
  pinMode(pin_, OUTPUT);
  digitalWrite(pin_, LOW);
  writeMicroseconds(readMicroseconds());  // re-clamp the stored pulse to the new range
  const uint8_t sreg = SREG;
  cli();
  channels[channel_].mask = digitalPinToBitMask(pin_);
  channels[channel_].port = portOutputRegister(port);
  if (!timerRunning || !(SERVO_TIMSK & _BV(SERVO_OCIE))) startTimer();
  SREG = sreg;
  return channel_;
}

void Servo::detach() {
  if (!attached()) return;
  const uint8_t sreg = SREG;
  cli();
  channels[channel_].port = &unusedPort;
  if (!anyAttached()) SERVO_TIMSK &= uint8_t(~_BV(SERVO_OCIE));
  SREG = sreg;
  digitalWrite(pin_, LOW);
}

void Servo::write(int value) {
  if (value < MIN_PULSE_WIDTH) {
    if (value < 0) value = 0;
    if (value > 180) value = 180;
    const uint32_t span = uint32_t(maxUs_ - minUs_);
    value = int(minUs_ + (uint32_t(value) * span + 90u) / 180u);
  }
  writeMicroseconds(value);
}

void Servo::writeMicroseconds(int us) {
  if (channel_ == INVALID_SERVO) return;
  if (us < int(minUs_)) us = minUs_;
  if (us > int(maxUs_)) us = maxUs_;
  const uint16_t ticks = usToTicks(uint16_t(us)) + kTrim;
  const uint8_t sreg = SREG;
  cli();
  channels[channel_].ticks = ticks;
  SREG = sreg;
}

int Servo::read() {
  const int us = readMicroseconds();
  if (us <= int(minUs_)) return 0;
  if (us >= int(maxUs_)) return 180;
  const uint32_t span = uint32_t(maxUs_ - minUs_);
  return int((uint32_t(us - minUs_) * 180u + span / 2) / span);
}

int Servo::readMicroseconds() {
  if (channel_ == INVALID_SERVO) return 0;
  const uint8_t sreg = SREG;
  cli();
  const uint16_t ticks = channels[channel_].ticks;
  SREG = sreg;
  return int(ticksToUs(uint16_t(ticks - kTrim)));
}

bool Servo::attached() { return channel_ != INVALID_SERVO && channels[channel_].port != &unusedPort; }

#endif  // ARDUINO_ARCH_AVR
