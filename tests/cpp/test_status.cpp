// The status table (detail/status_table.hpp): every status has a message, a unique snake_case
// name, and a field and a reason that its message is made of; the count and the numbering
// follow the list.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

#include "predstop/types.hpp"

namespace {

using predstop::Status;

int value(Status s) { return static_cast<int>(s); }

TEST(Status, CountAndNumberingFollowTheList) {
#define PREDSTOP_STATUS_VALUE(e, name, field, message) Status::e,
  constexpr Status listed[] = {PREDSTOP_STATUS_LIST(PREDSTOP_STATUS_VALUE)};
#undef PREDSTOP_STATUS_VALUE
  ASSERT_EQ(static_cast<int>(sizeof(listed) / sizeof(listed[0])), predstop::kStatusCount);
  for (int i = 0; i < predstop::kStatusCount; ++i) EXPECT_EQ(value(listed[i]), i);
}

TEST(Status, ExistingNumbersAreKept) {
  // Rows are only appended: the values a caller may have stored keep their meaning.
  EXPECT_EQ(value(Status::Ok), 0);
  EXPECT_EQ(value(Status::InvalidInertia), 1);
  EXPECT_EQ(value(Status::NotConfigured), 15);
  EXPECT_EQ(value(Status::NonFiniteMeasurement), 16);
  EXPECT_EQ(value(Status::Fault), 19);
  EXPECT_EQ(value(Status::TooFewSamples), 32);
  EXPECT_EQ(value(Status::InvalidPlausibilityBand), 50);
  EXPECT_EQ(value(Status::BrakeFault), 51);
  EXPECT_EQ(value(Status::InvalidRestCompliance), 67);
  EXPECT_EQ(value(Status::InvalidIterations), 68);
  EXPECT_EQ(value(Status::InvalidMinSamples), 69);
  EXPECT_EQ(value(Status::InvalidBrakeShare), 70);
  EXPECT_EQ(value(Status::InvalidMonitorSpread), 71);
}

TEST(Status, EveryStatusHasAMessageAUniqueNameAndItsField) {
  std::set<std::string> names, messages;
  for (int i = 0; i < predstop::kStatusCount; ++i) {
    const Status s = static_cast<Status>(i);
    const std::string message = predstop::status_message(s);
    const std::string name = predstop::status_name(s);
    const std::string field = predstop::status_field(s);
    SCOPED_TRACE(name);
    EXPECT_FALSE(message.empty());
    EXPECT_NE(message, "unknown status");
    ASSERT_FALSE(name.empty());
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"), std::string::npos);
    EXPECT_NE(name.front(), '_');
    EXPECT_NE(name.back(), '_');
    EXPECT_TRUE(names.insert(name).second) << "duplicate name";
    EXPECT_TRUE(messages.insert(message).second) << "duplicate message";
    // A parameter status names its field; its message starts with it ("field: …" or
    // "field/other_field: …").
    if (name.rfind("invalid_", 0) == 0) {
      EXPECT_FALSE(field.empty());
    }
    const std::string reason = predstop::status_reason(s);
    if (field.empty()) {
      EXPECT_EQ(reason, message);
    } else {
      ASSERT_GT(message.size(), field.size());
      EXPECT_EQ(message.compare(0, field.size(), field), 0) << message;
      EXPECT_TRUE(message[field.size()] == ':' || message[field.size()] == '/') << message;
      // The reason is the message after its fields: "<fields>: <reason>".
      ASSERT_FALSE(reason.empty());
      ASSERT_GT(message.size(), reason.size() + 2);
      const std::size_t head = message.size() - reason.size() - 2;
      EXPECT_EQ(message.substr(head), ": " + reason) << message;
      EXPECT_EQ(message.find(": "), head) << message;
    }
  }
}

TEST(Status, NamesAreTheSnakeCaseOfTheEnumerators) {
  EXPECT_STREQ(predstop::status_name(Status::Ok), "ok");
  EXPECT_STREQ(predstop::status_name(Status::NonFiniteMeasurement), "non_finite_measurement");
  EXPECT_STREQ(predstop::status_name(Status::BrakeFault), "brake_fault");
  EXPECT_STREQ(predstop::status_name(Status::InvalidDisturbanceHoldTime),
               "invalid_disturbance_hold_time");
}

TEST(Status, TheFixedStatusesSayWhatIsWrong) {
  EXPECT_STREQ(predstop::status_field(Status::InvalidBrakeShare), "brake_share");
  EXPECT_STREQ(predstop::status_field(Status::InvalidIterations), "iterations");
  EXPECT_STREQ(predstop::status_field(Status::InvalidMinSamples), "min_samples");
  EXPECT_STREQ(predstop::status_field(Status::Fault), "");
}

TEST(Status, TheReasonIsTheRuleWithoutTheField) {
  EXPECT_STREQ(predstop::status_reason(Status::InvalidInertia), "must be finite and > 0 [kg*m^2]");
  EXPECT_STREQ(predstop::status_reason(Status::InvalidFriction), "must be finite and >= 0");
  EXPECT_STREQ(predstop::status_reason(Status::NonFiniteMeasurement),
               predstop::status_message(Status::NonFiniteMeasurement));
}

TEST(Status, AValueOutsideTheListIsUnknown) {
  const Status outside = static_cast<Status>(predstop::kStatusCount);
  EXPECT_STREQ(predstop::status_message(outside), "unknown status");
  EXPECT_STREQ(predstop::status_name(outside), "unknown");
  EXPECT_STREQ(predstop::status_field(outside), "");
  EXPECT_STREQ(predstop::status_reason(outside), "unknown status");
}

}  // namespace
