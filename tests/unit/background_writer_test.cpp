// The sequence writer's thread: a write runs beside the caller, one at a time, and its failure
// comes out of the next wait().
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "core/errors.hpp"
#include "node/app/background_writer.hpp"

namespace cl {
namespace {

TEST(BackgroundWriter, WritesBesideTheCallerOneAtATime) {
  BackgroundWriter writer;
  EXPECT_LT(writer.wait(), 0.0);  // nothing in flight

  std::atomic<bool> release{false}, done{false};
  std::thread::id writerThread;
  writer.start([&] {
    writerThread = std::this_thread::get_id();
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    done = true;
  });
  // start() returned while the write is still blocked: it runs on a thread of its own.
  EXPECT_FALSE(done);
  EXPECT_THROW(writer.start([] {}), InternalError);  // one in flight at a time
  release = true;
  EXPECT_GE(writer.wait(), 20.0);
  EXPECT_TRUE(done);
  EXPECT_NE(writerThread, std::this_thread::get_id());
  EXPECT_LT(writer.wait(), 0.0);  // waited for: none in flight
}

TEST(BackgroundWriter, AFailedWriteComesOutOfTheNextWait) {
  BackgroundWriter writer;
  writer.start([] { throw InputError("out/a.0003.exr: cannot write file"); });
  try {
    (void)writer.wait();
    ADD_FAILURE() << "the write's error was lost";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "out/a.0003.exr: cannot write file");
  }
  // The writer is usable again (the caller ends the job, but nothing is left in flight).
  bool ran = false;
  writer.start([&] { ran = true; });
  EXPECT_GE(writer.wait(), 0.0);
  EXPECT_TRUE(ran);
}

TEST(BackgroundWriter, DestroyingItLetsTheWriteFinish) {
  std::atomic<bool> done{false};
  {
    BackgroundWriter writer;
    writer.start([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      done = true;
    });
  }
  EXPECT_TRUE(done);
}

}  // namespace
}  // namespace cl
