#pragma once
// The service's CAN output: the SocketCAN bus named in the `can:` config section and the
// publisher that feeds it from the output records (can_publisher.hpp). Owned and driven by the
// output task. A bus that cannot be opened is reported, not fatal: the driver keeps retrying.
#include <functional>
#include <memory>

#include "firmware_app/can/can_publisher.hpp"
#include "firmware_app/service/pipeline.hpp"

namespace deckloc::drivers {
class SocketCanBus;
}

namespace deckloc::app::can {

// What the CAN output did over a run, for metrics.json: the publisher's counts and the frames the
// driver dropped (expired, overflowed or failed in its transmit queue).
struct CanRunSummary {
  PublisherStats publisher;
  std::uint64_t tx_dropped = 0;
};

class CanOutput {
 public:
  // `report(stamp, is_error, text)` writes a row to health.csv (source "can").
  using Reporter = std::function<void(TimeNs, bool, const char*)>;
  CanOutput(Pipeline& pipeline, Reporter report);
  ~CanOutput();

  void on_record(const OutputRecord& record);
  void tick();  // after each drain of the output queue
  const PublisherStats& stats() const { return publisher_->stats(); }
  CanRunSummary summary() const;

 private:
  class Figures;
  Pipeline& p_;
  Reporter report_;
  std::unique_ptr<drivers::SocketCanBus> bus_;
  std::unique_ptr<Figures> figures_;
  std::unique_ptr<CanPublisher> publisher_;
  bool pacing_reported_ = false;
};

}  // namespace deckloc::app::can
