// Resets requested of a task from another thread (DL_Reset): one restart per request the task has
// not seen, requests arriving together are one, and a task made after a request does not act on it.
#include <gtest/gtest.h>

#include "firmware_app/runtime/reset_requests.hpp"

namespace deckloc::app {
namespace {

TEST(ResetRequests, EachWatchSeesEveryNewRequestOnceAndTogetherAsOne) {
  ResetRequests requests;
  ResetWatch lidar(requests), camera(requests);
  EXPECT_FALSE(lidar.take());
  requests.request();
  requests.request();
  EXPECT_TRUE(lidar.take());
  EXPECT_FALSE(lidar.take());
  EXPECT_TRUE(camera.take());  // the two tasks watch the same count independently
  requests.request();
  EXPECT_TRUE(lidar.take());
  const ResetWatch late(requests);
  ResetWatch late_copy = late;
  EXPECT_FALSE(late_copy.take());
}

}  // namespace
}  // namespace deckloc::app
