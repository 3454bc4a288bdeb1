#include <doctest/doctest.h>
#include <stddef.h>
#include <string.h>

#include <string>
#include <utility>
#include <vector>

#include "encoderless/calib/calibration_store.h"
#include "fakes/fake_eeprom.h"

using namespace encoderless;
using encoderless::fakes::FakeEeprom;

namespace {

typedef CalibrationStore<FakeEeprom> Store;

// Status compared by name, so a failure prints "write failed" vs "ok" (doctest cannot print the
// enum itself: ADL finds encoderless::toString first).
std::string S(Status s) { return encoderless::toString(s); }
#define CHECK_STATUS(x, want) CHECK(S(x) == S(want))
#define REQUIRE_STATUS(x, want) REQUIRE(S(x) == S(want))

// A different record per k (several fields change, as after a recalibration).
CalibrationRecord recordNo(uint32_t k) {
  CalibrationRecord r = CalibrationRecord::defaults();
  r.gyroBiasDps = 0.01f * float(k % 1000);
  r.calibrationDurationS = float(k);
  r.pidKp = 5.0f + 0.001f * float(k % 500);
  r.servo[kLeftMotor][kForward].deadZonePulseUs = uint16_t(1430 + k % 5);
  r.stepsDone = uint8_t(k);
  return r;
}

bool same(const CalibrationRecord& a, const CalibrationRecord& b) { return memcmp(&a, &b, sizeof a) == 0; }

struct Loaded {
  Status status;
  CalibrationRecord record;
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
};

template <typename S>
Loaded loadFrom(S& storage) {
  CalibrationStore<S> store(storage);
  Loaded l;
  memset(&l.record, 0, sizeof l.record);
  l.info.slot = 0x55;
  l.status = store.load(l.record, &l.info);
  return l;
}

// Physical writes a save of rec makes on this EEPROM state.
uint32_t writesOfSave(const FakeEeprom& start, const CalibrationRecord& rec) {
  FakeEeprom e = start;
  Store s(e);
  const uint32_t before = e.totalWrites();
  REQUIRE_STATUS(s.save(rec), Status::Ok);
  return e.totalWrites() - before;
}

// A Storage wrapper whose power dies after `budget` physical writes; the interrupted write leaves
// `garbage` in its byte (a torn EEPROM cell can hold anything, including the commit marker).
struct TearingStorage {
  FakeEeprom& e;
  uint32_t budget;
  uint8_t garbage;
  bool dead;
  uint16_t size() const { return e.size(); }
  uint8_t read(uint16_t a) const { return e.read(a); }
  bool write(uint16_t a, uint8_t v) {
    if (e.read(a) == v) return true;
    if (dead) return false;
    if (budget == 0) {
      e.data()[a] = garbage;
      dead = true;
      return false;
    }
    --budget;
    return e.write(a, v);
  }
};

// A Storage that says yes to every write and does nothing (a dead EEPROM or a write-protected one).
struct LyingStorage {
  FakeEeprom& e;
  uint16_t size() const { return e.size(); }
  uint8_t read(uint16_t a) const { return e.read(a); }
  bool write(uint16_t, uint8_t) { return true; }
};

// Records every physical write (address, value) in order.
struct LoggingStorage {
  FakeEeprom& e;
  std::vector<std::pair<uint16_t, uint8_t> > log;
  uint16_t size() const { return e.size(); }
  uint8_t read(uint16_t a) const { return e.read(a); }
  bool write(uint16_t a, uint8_t v) {
    if (e.read(a) != v) log.push_back(std::make_pair(a, v));
    return e.write(a, v);
  }
};

// A Storage with one cell that no longer takes a new value but reports success (worn out).
struct StuckCellStorage {
  FakeEeprom& e;
  uint16_t stuck;
  uint16_t size() const { return e.size(); }
  uint8_t read(uint16_t a) const { return e.read(a); }
  bool write(uint16_t a, uint8_t v) { return a == stuck ? true : e.write(a, v); }
};

// Cut power at every write of a save of `next` onto `start`, with and without a torn byte, and
// check what a reboot loads. `old` is the record load() gave before (nullptr: Empty before).
void cutAtEveryWrite(const FakeEeprom& start, const CalibrationRecord* old, const CalibrationRecord& next) {
  Loaded before;
  {
    FakeEeprom e = start;
    before = loadFrom(e);
  }
  REQUIRE_STATUS(before.status, (old ? Status::Ok : Status::Empty));
  const uint32_t w = writesOfSave(start, next);
  REQUIRE(w >= 2);
  for (uint32_t n = 0; n <= w + 1; ++n) {
    for (int tear = 0; tear < 2; ++tear) {
      CAPTURE(n);
      CAPTURE(tear);
      FakeEeprom e = start;
      Store s(e);
      e.cutPowerAfter(n, tear != 0);
      const Status saved = s.save(next);
      e.restorePower();
      const Loaded after = loadFrom(e);
      if (n < w) {
        // Every write before the commit marker: the reboot sees exactly what was there before.
        CHECK_STATUS(saved, Status::WriteFailed);
        CHECK_STATUS(after.status, before.status);
        if (old) {
          CHECK(same(after.record, *old));
          CHECK(after.info.slot == before.info.slot);
          CHECK(after.info.sequence == before.info.sequence);
        }
      } else {
        CHECK_STATUS(saved, Status::Ok);
        CHECK_STATUS(after.status, Status::Ok);
        CHECK(same(after.record, next));
        CHECK(after.info.slot != before.info.slot);
        CHECK(after.info.sequence == uint16_t(old ? before.info.sequence + 1 : 1));
      }
    }
  }
  // A torn byte may hold any value; whatever it holds, the old or the new record loads.
  const uint8_t garbage[] = {0x00, 0xA5, 0x45, 0x4C, 0x5A, 0x01};
  for (uint8_t g : garbage) {
    for (uint32_t n = 0; n < w; ++n) {
      CAPTURE(n);
      CAPTURE(int(g));
      FakeEeprom e = start;
      TearingStorage t{e, n, g, false};
      CalibrationStore<TearingStorage> s(t);
      CHECK_STATUS(s.save(next), Status::WriteFailed);
      const Loaded after = loadFrom(e);
      const bool isOld = old ? (after.status == Status::Ok && same(after.record, *old))
                             : after.status == Status::Empty;
      const bool isNew = after.status == Status::Ok && same(after.record, next);
      CHECK((isOld || isNew));
      // Only a torn commit marker that happens to read 0xA5 can complete the new record.
      if (n + 1 < w || g != 0xA5) CHECK(isOld);
    }
  }
}

}  // namespace

TEST_CASE("sizes: record, slot and both slots fit the Uno's EEPROM with room to spare") {
  CHECK(sizeof(CalibrationRecord) == 208);
  CHECK(Store::slotBytes() == 218);
  CHECK(kCalibrationSlotStride + Store::slotBytes() == 474);  // bytes 0..473 of 1024
  FakeEeprom uno(1024);
  CHECK(Store(uno).fits());
  FakeEeprom tiny(450);
  CHECK_FALSE(Store(tiny).fits());
  CHECK(Store(tiny, 0, Store::slotBytes()).fits());  // packed slots: 436 bytes
  CHECK_FALSE(Store(uno, 0, Store::slotBytes() - 1).fits());  // overlapping slots
  CHECK_FALSE(Store(uno, 600).fits());
}

TEST_CASE("sequence comparison wraps around") {
  CHECK(detail::sequenceNewer(2, 1));
  CHECK_FALSE(detail::sequenceNewer(1, 2));
  CHECK_FALSE(detail::sequenceNewer(7, 7));
  CHECK(detail::sequenceNewer(0, 65535));
  CHECK(detail::sequenceNewer(3, 65530));
  CHECK_FALSE(detail::sequenceNewer(65535, 0));
}

TEST_CASE("blank EEPROM (erased 0xFF or zeroed) loads as Empty and leaves the output alone") {
  const uint8_t fills[] = {0xFF, 0x00};
  for (uint8_t f : fills) {
    FakeEeprom e;
    e.fill(f);
    Store s(e);
    CalibrationRecord r = recordNo(3);
    CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
    CHECK_STATUS(s.load(r, &info), Status::Empty);
    CHECK(info.slot == kCalibrationNoSlot);
    CHECK(same(r, recordNo(3)));
    CHECK(s.slotState(0) == SlotState::Unused);
    CHECK(s.slotState(1) == SlotState::Unused);
  }
}

TEST_CASE("saves alternate slots, sequence counts up, load returns the newest") {
  FakeEeprom e;
  Store s(e);
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  for (uint32_t k = 1; k <= 6; ++k) {
    REQUIRE_STATUS(s.save(recordNo(k), &info), Status::Ok);
    CHECK(info.slot == (k % 2 == 1 ? 0 : 1));
    CHECK(info.sequence == k);
    const Loaded l = loadFrom(e);
    CHECK_STATUS(l.status, Status::Ok);
    CHECK(same(l.record, recordNo(k)));
    CHECK(l.info.slot == info.slot);
    CHECK(l.info.sequence == k);
    CHECK(l.info.formatVersion == kCalibrationFormatVersion);
    if (k >= 2) {
      CHECK(s.slotState(0) == SlotState::Valid);
      CHECK(s.slotState(1) == SlotState::Valid);
    }
  }
}

TEST_CASE("a save never touches the newest slot nor any byte outside the store") {
  FakeEeprom e;
  for (uint16_t a = 0; a < e.size(); ++a) e.data()[a] = uint8_t(a * 7 + 3);
  const std::vector<uint8_t> pattern = e.bytes();
  const uint16_t kBase = 300, kStride = 240;  // a store away from address 0, slots not 256 apart
  Store s(e, kBase, kStride);
  REQUIRE(s.fits());
  for (uint32_t k = 1; k <= 5; ++k) {
    CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
    std::vector<uint8_t> before = e.bytes();
    Store probe(e, kBase, kStride);
    CalibrationRecord dummy;
    const bool hadNewest = probe.load(dummy, &info) == Status::Ok;
    const uint8_t newestSlot = info.slot;
    REQUIRE_STATUS(s.save(recordNo(k)), Status::Ok);
    if (hadNewest) {
      const uint16_t a = s.slotAddress(newestSlot);
      CHECK(memcmp(&before[a], &e.bytes()[a], Store::slotBytes()) == 0);
    }
  }
  for (uint16_t a = 0; a < e.size(); ++a) {
    const bool inA = a >= kBase && a < kBase + Store::slotBytes();
    const bool inB = a >= kBase + kStride && a < kBase + kStride + Store::slotBytes();
    if (!inA && !inB && e.bytes()[a] != pattern[a]) FAIL("byte " << a << " outside the store changed");
  }
}

TEST_CASE("power cut at every write of a first-ever save: Empty before the commit, the new record after") {
  FakeEeprom blank;
  cutAtEveryWrite(blank, nullptr, recordNo(1));
  FakeEeprom zeroed;
  zeroed.fill(0x00);
  cutAtEveryWrite(zeroed, nullptr, recordNo(1));
}

TEST_CASE("power cut at every write of a save into slot B keeps the record in slot A") {
  FakeEeprom e;
  Store s(e);
  const CalibrationRecord r1 = recordNo(1);
  REQUIRE_STATUS(s.save(r1), Status::Ok);  // slot A, sequence 1
  cutAtEveryWrite(e, &r1, recordNo(2));
}

TEST_CASE("power cut at every write of a save into slot A (over an older record) keeps slot B") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);  // A
  const CalibrationRecord r2 = recordNo(2);
  REQUIRE_STATUS(s.save(r2), Status::Ok);  // B
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  CalibrationRecord tmp;
  REQUIRE_STATUS(s.load(tmp, &info), Status::Ok);
  REQUIRE(info.slot == 1);
  cutAtEveryWrite(e, &r2, recordNo(3));  // targets A
  // Saving the very same record again (only sequence, CRC and marker change) is just as safe.
  cutAtEveryWrite(e, &r2, r2);
}

TEST_CASE("power cut during a save after the sequence wrapped") {
  FakeEeprom e;
  Store s(e);
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  for (uint32_t k = 1; k <= 65535u; ++k) REQUIRE_STATUS(s.save(recordNo(k), &info), Status::Ok);
  CHECK(info.sequence == 65535);
  const Loaded l = loadFrom(e);
  REQUIRE_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(65535)));
  CHECK(l.info.sequence == 65535);
  // The next save has sequence 0 and must count as newer than 65535, even when interrupted.
  cutAtEveryWrite(e, &l.record, recordNo(65536));
  REQUIRE_STATUS(s.save(recordNo(65536), &info), Status::Ok);
  CHECK(info.sequence == 0);
  REQUIRE_STATUS(s.save(recordNo(65537), &info), Status::Ok);
  CHECK(info.sequence == 1);
  const Loaded w = loadFrom(e);
  CHECK_STATUS(w.status, Status::Ok);
  CHECK(same(w.record, recordNo(65537)));
  CHECK(w.info.sequence == 1);
}

TEST_CASE("one corrupted byte anywhere in the newest slot: the older record loads") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);  // A, seq 1
  REQUIRE_STATUS(s.save(recordNo(2)), Status::Ok);  // B, seq 2
  const uint8_t flips[] = {0x01, 0x80, 0xFF};
  for (uint8_t slot = 0; slot < 2; ++slot) {
    for (uint16_t i = 0; i < Store::slotBytes(); ++i) {
      for (uint8_t x : flips) {
        FakeEeprom c = e;
        c.data()[s.slotAddress(slot) + i] ^= x;
        const Loaded l = loadFrom(c);
        CAPTURE(int(slot));
        CAPTURE(i);
        CAPTURE(int(x));
        REQUIRE_STATUS(l.status, Status::Ok);
        CHECK(same(l.record, recordNo(slot == 1 ? 1 : 2)));
        CHECK(l.info.slot == 1 - slot);
      }
    }
  }
}

TEST_CASE("both slots corrupt: Corrupt; one corrupt and one never written: Corrupt") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);
  {
    FakeEeprom c = e;  // only A written, and it is damaged
    c.data()[s.slotAddress(0) + 40] ^= 0x10;
    CHECK_STATUS(loadFrom(c).status, Status::Corrupt);
    CHECK(Store(c).slotState(0) == SlotState::Corrupt);
  }
  REQUIRE_STATUS(s.save(recordNo(2)), Status::Ok);
  FakeEeprom c = e;
  c.data()[s.slotAddress(0) + 100] ^= 0x04;
  c.data()[s.slotAddress(1) + 5] ^= 0x01;  // payload size field
  CalibrationRecord r = recordNo(9);
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  CHECK_STATUS(Store(c).load(r, &info), Status::Corrupt);
  CHECK(info.slot == kCalibrationNoSlot);
  CHECK(same(r, recordNo(9)));  // untouched
  // A later save repairs it: the store starts over in slot A.
  Store sc(c);
  REQUIRE_STATUS(sc.save(recordNo(3), &info), Status::Ok);
  CHECK(info.sequence == 1);
  const Loaded l = loadFrom(c);
  CHECK_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(3)));
}

namespace {
// A later, larger format of the record (what a future library version might store).
struct RecordV2 {
  CalibrationRecord v1;
  float extra[4];
};
typedef CalibrationStore<FakeEeprom, RecordV2, kCalibrationFormatVersion + 1> StoreV2;
}  // namespace

TEST_CASE("a record of an older format is reported as OldVersion and refused") {
  FakeEeprom e;
  Store v1(e);
  REQUIRE_STATUS(v1.save(recordNo(1)), Status::Ok);
  REQUIRE_STATUS(v1.save(recordNo(2)), Status::Ok);
  StoreV2 v2(e);
  RecordV2 r;
  memset(&r, 0x33, sizeof r);
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  CHECK_STATUS(v2.load(r, &info), Status::OldVersion);
  CHECK(info.formatVersion == kCalibrationFormatVersion);
  CHECK(info.slot == 1);
  CHECK(info.sequence == 2);
  CHECK(r.extra[0] != 0.0f);  // untouched (0x33 pattern)
  CHECK(v2.slotState(0) == SlotState::OldVersion);
  // The new version saves next to the old record (which a cut would leave loadable for v1).
  RecordV2 n;
  memset(&n, 0, sizeof n);
  n.v1 = recordNo(7);
  n.extra[2] = 1.5f;
  REQUIRE_STATUS(v2.save(n, &info), Status::Ok);
  CHECK(info.slot == 0);
  CHECK(info.sequence == 3);
  RecordV2 back;
  CHECK_STATUS(v2.load(back, &info), Status::Ok);
  CHECK(memcmp(&back, &n, sizeof n) == 0);
  // Older code sees a newer format it cannot read; it still finds its own record in slot B.
  CHECK(v1.slotState(0) == SlotState::NewerVersion);
  const Loaded l = loadFrom(e);
  CHECK_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(2)));
  // Only a newer format stored: older code calls that Corrupt (nothing it can use).
  FakeEeprom only2;
  StoreV2 w(only2);
  REQUIRE_STATUS(w.save(n), Status::Ok);
  CHECK_STATUS(loadFrom(only2).status, Status::Corrupt);
}

TEST_CASE("erase forgets the calibration, and a cut during erase keeps the newest") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);
  REQUIRE_STATUS(s.save(recordNo(2)), Status::Ok);
  {
    FakeEeprom c = e;
    c.cutPowerAfter(1);  // the older slot is cleared first
    CHECK_STATUS(Store(c).erase(), Status::WriteFailed);
    c.restorePower();
    const Loaded l = loadFrom(c);
    CHECK_STATUS(l.status, Status::Ok);
    CHECK(same(l.record, recordNo(2)));
  }
  const uint32_t before = e.totalWrites();
  CHECK_STATUS(s.erase(), Status::Ok);
  CHECK(e.totalWrites() - before == 2);  // one marker byte per slot
  CHECK_STATUS(loadFrom(e).status, Status::Empty);
  CHECK_STATUS(s.erase(), Status::Ok);
  CHECK(e.totalWrites() - before == 2);  // nothing left to clear
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  REQUIRE_STATUS(s.save(recordNo(5), &info), Status::Ok);
  const Loaded l = loadFrom(e);
  CHECK_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(5)));
}

TEST_CASE("writes that silently do not happen are caught before the commit") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);
  LyingStorage lie{e};
  CalibrationStore<LyingStorage> ls(lie);
  CHECK_STATUS(ls.save(recordNo(2)), Status::VerifyFailed);
  const Loaded l = loadFrom(e);
  CHECK_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(1)));
}

TEST_CASE("write order: clear the target's marker first, set it last, never touch the other slot") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);  // A
  REQUIRE_STATUS(s.save(recordNo(2)), Status::Ok);  // B
  for (uint32_t k = 3; k <= 4; ++k) {
    LoggingStorage l{e, {}};
    CalibrationStore<LoggingStorage> ls(l);
    CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
    REQUIRE_STATUS(ls.save(recordNo(k), &info), Status::Ok);
    const uint16_t a = ls.slotAddress(info.slot);
    REQUIRE(l.log.size() >= 4);
    CHECK(l.log.front().first == a + 3);
    CHECK(l.log.front().second == 0x00);
    CHECK(l.log.back().first == a + 3);
    CHECK(l.log.back().second == 0xA5);
    for (size_t i = 1; i + 1 < l.log.size(); ++i) {
      CHECK(l.log[i].first >= a);
      CHECK(l.log[i].first < a + Store::slotBytes());
      CHECK(l.log[i].first != a + 3);
    }
  }
}

TEST_CASE("a worn cell that does not take its value is caught before the commit") {
  FakeEeprom e;
  Store s(e);
  REQUIRE_STATUS(s.save(recordNo(1)), Status::Ok);  // A; the next save goes to B
  // calibrationDurationS differs between records 1 and 2; make its first byte in slot B stick.
  StuckCellStorage st{e, uint16_t(s.slotAddress(1) + kCalibrationHeaderSize +
                                  offsetof(CalibrationRecord, calibrationDurationS) + 3)};
  CalibrationStore<StuckCellStorage> ss(st);
  CHECK_STATUS(ss.save(recordNo(2)), Status::VerifyFailed);
  CHECK(e.read(uint16_t(s.slotAddress(1) + 3)) != 0xA5);  // not committed
  const Loaded l = loadFrom(e);
  CHECK_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(1)));
}

TEST_CASE("slots that do not fit give InvalidArgument and write nothing") {
  FakeEeprom small(300);
  Store s(small);
  CalibrationRecord r = recordNo(1);
  CHECK_STATUS(s.load(r), Status::InvalidArgument);
  CHECK_STATUS(s.save(r), Status::InvalidArgument);
  CHECK_STATUS(s.erase(), Status::InvalidArgument);
  CHECK(small.totalWrites() == 0);
}

TEST_CASE("10 000 saves: slots alternate and EEPROM wear stays spread and bounded") {
  FakeEeprom e;
  Store s(e);
  const uint32_t kSaves = 10000;
  uint32_t perSlot[2] = {0, 0};
  CalibrationSlotInfo info = {kCalibrationNoSlot, 0, 0};
  for (uint32_t k = 1; k <= kSaves; ++k) {
    REQUIRE_STATUS(s.save(recordNo(k), &info), Status::Ok);
    ++perSlot[info.slot];
  }
  CHECK(perSlot[0] == kSaves / 2);
  CHECK(perSlot[1] == kSaves / 2);
  const Loaded l = loadFrom(e);
  CHECK_STATUS(l.status, Status::Ok);
  CHECK(same(l.record, recordNo(kSaves)));

  uint32_t maxWear = 0, maxPayloadWear = 0, total = 0;
  uint16_t maxAt = 0;
  for (uint16_t a = 0; a < e.size(); ++a) {
    const uint32_t w = e.writeCount(a);
    total += w;
    if (w > maxWear) {
      maxWear = w;
      maxAt = a;
    }
    for (uint8_t slot = 0; slot < 2; ++slot) {
      const uint16_t p = uint16_t(s.slotAddress(slot) + kCalibrationHeaderSize);
      if (a >= p && a < p + sizeof(CalibrationRecord) && w > maxPayloadWear) maxPayloadWear = w;
    }
  }
  MESSAGE("10000 saves: " << total << " byte writes (" << double(total) / kSaves << " per save), max "
                          << maxWear << " at address " << maxAt << ", max payload byte " << maxPayloadWear);
  // Each slot takes half the saves; its commit marker is cleared and set once per save there.
  CHECK(maxWear <= 2 * perSlot[0]);
  CHECK((maxAt == s.slotAddress(0) + 3 || maxAt == s.slotAddress(1) + 3));
  // A payload byte is written at most once per save to its slot, and unchanged bytes never.
  CHECK(maxPayloadWear <= perSlot[0]);
  CHECK(total < kSaves * 30);  // recordNo changes a handful of fields: far below 218 bytes a save
  // Bytes outside the two slots were never written.
  for (uint16_t a = 0; a < e.size(); ++a) {
    const bool inside = (a < Store::slotBytes()) ||
                        (a >= kCalibrationSlotStride && a < kCalibrationSlotStride + Store::slotBytes());
    if (!inside && e.writeCount(a) != 0) FAIL("address " << a << " outside the store was written");
  }
  // The same record saved again costs only the header bytes that change.
  const uint32_t before = e.totalWrites();
  REQUIRE_STATUS(s.save(recordNo(kSaves - 1)), Status::Ok);  // what the target slot already holds
  CHECK(e.totalWrites() - before <= 6);
}
