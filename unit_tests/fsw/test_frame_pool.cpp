#include <CppUTest/TestHarness.h>

#include <atomic>
#include <thread>

#include "fsw/frame_pool.hpp"

TEST_GROUP(FramePool) {
  fsw::FramePool* pool;
  void setup() override {
    fsw::FramePoolConfig cfg;
    cfg.slots = 3;
    cfg.width = 64;
    cfg.height = 48;
    pool = new fsw::FramePool(cfg);
  }
  void teardown() override { delete pool; }
  fsw::FrameHandle write_frame(std::uint8_t fill, std::uint32_t seq) {
    fsw::FrameHandle h;
    std::uint8_t* px = nullptr;
    CHECK_TRUE(pool->acquire(h, px));
    for (std::size_t i = 0; i < pool->frame_bytes(); ++i) px[i] = fill;
    fsw::dev::CameraFrameMeta m;
    m.sequence = seq;
    m.width = 64;
    m.height = 48;
    CHECK_TRUE(pool->publish(h, m));
    return h;
  }
};

TEST(FramePool, NewestFrameIsReadableWhileRetained) {
  CHECK_EQUAL(64u * 48u, pool->frame_bytes());
  fsw::FrameHandle none;
  CHECK_FALSE(pool->newest(none));
  const fsw::FrameHandle h = write_frame(7, 100);
  fsw::FrameHandle n;
  CHECK_TRUE(pool->newest(n));
  CHECK_EQUAL(h.slot, n.slot);
  CHECK_EQUAL(h.sequence, n.sequence);
  CHECK_TRUE(pool->retain(n));
  CHECK_EQUAL(7, pool->pixels(n)[100]);
  fsw::dev::CameraFrameMeta m;
  CHECK_TRUE(pool->meta(n, m));
  CHECK_EQUAL(100u, m.sequence);
  pool->release(n);
}

TEST(FramePool, RetainedSlotIsNotRecycledAndStaleHandleIsRefused) {
  const fsw::FrameHandle first = write_frame(1, 1);
  CHECK_TRUE(pool->retain(first));  // reader holds frame 1
  write_frame(2, 2);
  write_frame(3, 3);
  // Three slots: 1 (retained), 2 (released: not newest), 3 (newest). Next acquire reuses 2.
  const fsw::FrameHandle h4 = write_frame(4, 4);
  CHECK_TRUE(h4.slot != first.slot);
  CHECK_EQUAL(1, pool->pixels(first)[0]);  // reader's frame untouched
  pool->release(first);
  // A handle to a recycled slot cannot be retained.
  write_frame(5, 5);
  write_frame(6, 6);
  CHECK_FALSE(pool->retain(first));
  CHECK(pool->pixels(first) == nullptr);
}

TEST(FramePool, ExhaustionIsCountedNotFatal) {
  fsw::FrameHandle a, b, c, d;
  std::uint8_t* px;
  CHECK_TRUE(pool->acquire(a, px));
  CHECK_TRUE(pool->acquire(b, px));
  CHECK_TRUE(pool->acquire(c, px));
  CHECK_FALSE(pool->acquire(d, px));
  CHECK(px == nullptr);
  CHECK_FALSE(d.valid());
  CHECK_EQUAL(1u, pool->acquire_failures());
  pool->abandon(b);
  CHECK_EQUAL(1, pool->free_count());
  CHECK_TRUE(pool->acquire(d, px));
}

TEST(FramePool, PublishTwiceOrUnknownHandleRefused) {
  const fsw::FrameHandle h = write_frame(1, 1);
  fsw::dev::CameraFrameMeta m;
  CHECK_FALSE(pool->publish(h, m));
  fsw::FrameHandle bogus;
  bogus.slot = 9;
  bogus.sequence = 1;
  CHECK_FALSE(pool->publish(bogus, m));
  CHECK_FALSE(pool->retain(bogus));
  pool->release(bogus);  // harmless
}

TEST(FramePool, WriterAndReaderThreadsNeverSeeTornFrames) {
  std::atomic<bool> stop{false};
  std::atomic<int> torn{0}, reads{0};
  std::thread reader([&] {
    while (!stop.load()) {
      fsw::FrameHandle h;
      if (!pool->newest(h) || !pool->retain(h)) continue;
      const std::uint8_t* px = pool->pixels(h);
      const std::uint8_t v = px[0];
      for (std::size_t i = 0; i < pool->frame_bytes(); i += 97) {
        if (px[i] != v) ++torn;
      }
      ++reads;
      pool->release(h);
    }
  });
  // The reader thread may not be scheduled until the writer is done on a loaded
  // two-core machine, so keep writing until both sides have done real work (bounded).
  constexpr int kMinWrites = 3000;
  constexpr int kMinReads = 100;
  constexpr int kMaxWrites = 2000000;
  for (int i = 0; i < kMaxWrites && (i < kMinWrites || reads.load() < kMinReads); ++i) {
    fsw::FrameHandle h;
    std::uint8_t* px;
    if (!pool->acquire(h, px)) continue;
    for (std::size_t k = 0; k < pool->frame_bytes(); ++k) px[k] = static_cast<std::uint8_t>(i);
    fsw::dev::CameraFrameMeta m;
    pool->publish(h, m);
  }
  stop = true;
  reader.join();
  CHECK_EQUAL(0, torn.load());
  CHECK_TRUE(reads.load() >= kMinReads);
}

TEST_GROUP(FramePoolSizing){};

TEST(FramePoolSizing, AnUnsizedPoolTakesTheCameraSizeOnceAndRefusesAnother) {
  fsw::FramePoolConfig cfg;
  cfg.slots = 2;  // no width/height: the camera table sizes it
  fsw::FramePool pool(cfg);
  CHECK_FALSE(pool.sized());
  fsw::FrameHandle h;
  std::uint8_t* px = nullptr;
  CHECK_FALSE(pool.acquire(h, px));  // nothing to write into yet
  CHECK_EQUAL(1u, pool.acquire_failures());
  CHECK_FALSE(pool.size_for_camera(8, 480));  // below the 16 px floor
  CHECK(pool.size_for_camera(752, 480));
  CHECK(pool.sized());
  CHECK_EQUAL(752, pool.width());
  CHECK_EQUAL(752u * 480u, pool.frame_bytes());
  CHECK(pool.size_for_camera(752, 480));        // the same size again: fine
  CHECK_FALSE(pool.size_for_camera(1280, 720));  // another camera: refused, size kept
  CHECK_EQUAL(480, pool.height());
  CHECK(pool.acquire(h, px));
  CHECK(px != nullptr);
}
