// framework::Comm on one rank (what every program gets without mpirun), and the pieces the
// ranks use to split and join: shares of an index range, blobs written and read back.

#include <gtest/gtest.h>

#include "framework/distributed/comm.h"

namespace {

TEST(Comm, OneRankGetsItsOwnBlobBack) {
  framework::Comm one;
  EXPECT_EQ(one.rank(), 0);
  EXPECT_EQ(one.size(), 1);
  EXPECT_FALSE(one.distributed());
  framework::ByteWriter w;
  w.put<int>(7);
  auto all = one.allgather(w.bytes());
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0], w.bytes());
  auto gathered = one.gather(w.bytes());
  ASSERT_EQ(gathered.size(), 1u);
  EXPECT_EQ(gathered[0], w.bytes());
  EXPECT_EQ(one.collectives(), 2u);
}

TEST(Comm, SharesCoverTheRangeInOrderAndInWholeBlocks) {
  framework::Comm one;
  EXPECT_EQ(one.share(10).begin, 0);
  EXPECT_EQ(one.share(10).end, 10);
  EXPECT_EQ(one.share(0, 1024).size(), 0);
  // 2,500 casts in blocks of 1,024 over two ranks: 2 blocks, then the short third.
  auto r0 = framework::Comm::shareOf(0, 2, 2500, 1024), r1 = framework::Comm::shareOf(1, 2, 2500, 1024);
  EXPECT_EQ(r0.begin, 0);
  EXPECT_EQ(r0.end, 2048);
  EXPECT_EQ(r1.begin, 2048);
  EXPECT_EQ(r1.end, 2500);
  // Any count over any group: consecutive, covering, in whole blocks but the last.
  for (int size : {1, 2, 3, 7})
    for (std::int64_t count : {0, 1, 5, 1023, 1024, 1025, 10000}) {
      std::int64_t at = 0;
      for (int rank = 0; rank < size; ++rank) {
        auto r = framework::Comm::shareOf(rank, size, count, 1024);
        if (r.size() == 0) continue;
        EXPECT_EQ(r.begin, at) << size << " " << count << " " << rank;
        EXPECT_TRUE(r.begin % 1024 == 0);
        at = r.end;
      }
      EXPECT_EQ(at, count) << size << " ranks, " << count << " items";
    }
}

TEST(Comm, BlobsRoundTripAndJoinInOrder) {
  framework::ByteWriter a, b;
  a.putVector(std::vector<float>{1, 2}).put<std::uint64_t>(3);
  b.putVector(std::vector<float>{4}).put<std::uint64_t>(5);
  std::vector<float> joined;
  std::uint64_t sum = 0;
  for (const auto* w : {&a, &b}) {
    framework::ByteReader r(w->bytes());
    r.appendVector(joined);
    sum += r.get<std::uint64_t>();
    EXPECT_TRUE(r.done());
  }
  EXPECT_EQ(joined, (std::vector<float>{1, 2, 4}));
  EXPECT_EQ(sum, 8u);
}

TEST(Comm, AShortBlobIsAnErrorNotARead) {
  framework::ByteWriter w;
  w.put<std::uint64_t>(1000);  // says 1,000 floats follow; none do
  framework::ByteReader r(w.bytes());
  std::vector<float> v;
  EXPECT_THROW(r.appendVector(v), std::runtime_error);
}

}  // namespace
