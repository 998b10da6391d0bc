// The access grant is the one rule behind the audit and the permissions
// documents: both are checked here against it.
#include <gtest/gtest.h>

#include "visform/core/error.hpp"
#include "visform/dds/access.hpp"
#include "visform/dds/domain.hpp"
#include "visform/dds/isolation.hpp"
#include "visform/dds/permissions.hpp"

namespace visform::dds {
namespace {

TEST(Access, EachServiceInItsOwnDirection) {
  const std::vector<std::string> own{"robot2"};
  using K = EndpointKind;
  EXPECT_EQ(isolationViolation("robot2/vision", "rt/robot2/camera/image_raw", own, K::Reader), std::nullopt);
  EXPECT_EQ(isolationViolation("robot2/vision", "rt/robot2/observations", own, K::Writer), std::nullopt);
  EXPECT_EQ(isolationViolation("robot2/controller", "rt/robot2/observations", own, K::Reader), std::nullopt);
  EXPECT_EQ(isolationViolation("robot2/controller", "rt/robot2/cmd_vel", own, K::Writer), std::nullopt);
  // own robot, wrong service or direction
  const auto v = isolationViolation("robot2/vision", "rt/robot2/cmd_vel", own, K::Writer);
  ASSERT_TRUE(v.has_value());
  EXPECT_NE(v->find("may not write rt/robot2/cmd_vel"), std::string::npos) << *v;
  EXPECT_TRUE(isolationViolation("robot2/vision", "rt/robot2/odom", own, K::Reader).has_value());
  EXPECT_TRUE(isolationViolation("robot2/controller", "rt/robot2/cmd_vel", own, K::Reader).has_value());
  EXPECT_TRUE(isolationViolation("robot2/controller", "rt/robot2/camera/image_raw", own, K::Reader).has_value());
  // another robot's topic names it
  const auto o = isolationViolation("robot2/vision", "rt/robot1/camera/image_raw", own, K::Reader);
  ASSERT_TRUE(o.has_value());
  EXPECT_NE(o->find("robot1"), std::string::npos);
}

TEST(Access, WorldAuditAndOthers) {
  ASSERT_TRUE(accessGrant("world").has_value());
  EXPECT_TRUE(matchesAny(accessGrant("world")->publish, "rt/world/ground_truth"));
  EXPECT_TRUE(matchesAny(accessGrant("world")->partitions, "robot12"));
  ASSERT_TRUE(accessGrant("audit").has_value());
  EXPECT_TRUE(accessGrant("audit")->publish.empty() && accessGrant("audit")->subscribe.empty());
  EXPECT_FALSE(accessGrant("robots").has_value());
  EXPECT_FALSE(accessGrant("recorder").has_value());
}

TEST(Access, PatternsAreFnmatchAsFastDdsUsesThem) {
  EXPECT_TRUE(matchesAny({"robot*"}, "robot3"));
  EXPECT_FALSE(matchesAny({"robot3"}, "robot*"));  // an endpoint's wildcard partition is no grant
  EXPECT_TRUE(matchesAny({"rt/robot2/*"}, "rt/robot2/camera/image_raw"));
  EXPECT_FALSE(matchesAny({"rt/robot2/*"}, "rt/robot21/odom"));
}

TEST(Permissions, DocumentIsTheGrant) {
  const auto x = permissionsXml("robot3/controller", "CN=robot3/controller,O=visform",
                                {"2026-01-01T00:00:00", "2027-01-01T00:00:00"});
  const auto g = accessGrant("robot3/controller");
  for (const auto& t : g->publish) EXPECT_NE(x.find("<topic>" + t + "</topic>"), std::string::npos) << t;
  for (const auto& t : g->subscribe) EXPECT_NE(x.find("<topic>" + t + "</topic>"), std::string::npos) << t;
  EXPECT_NE(x.find("<partition>robot3</partition>"), std::string::npos);
  EXPECT_EQ(x.find("<topic>rt/robot3/camera/image_raw</topic>"), std::string::npos);
  EXPECT_NE(x.find("<subject_name>CN=robot3/controller,O=visform</subject_name>"), std::string::npos);
  EXPECT_NE(x.find("<default>DENY</default>"), std::string::npos);
  EXPECT_NE(x.find("<max>232</max>"), std::string::npos);
}

TEST(Permissions, BadInputIsAnInputError) {
  EXPECT_THROW(permissionsXml("robots", "CN=x", {"2026-01-01T00:00:00", "2027-01-01T00:00:00"}), core::InputError);
  EXPECT_THROW(permissionsXml("world", "CN=x", {"2026-01-01", "2027-01-01T00:00:00"}), core::InputError);
  EXPECT_THROW(protectionFromString("loud", "--protection"), core::InputError);
}

TEST(Governance, ProtectionKinds) {
  const auto s = governanceXml(Protection::Sign), e = governanceXml(Protection::Encrypt);
  for (const auto& g : {s, e}) {
    EXPECT_NE(g.find("<allow_unauthenticated_participants>false<"), std::string::npos);
    EXPECT_NE(g.find("<enable_join_access_control>true<"), std::string::npos);
    EXPECT_NE(g.find("<rtps_protection_kind>SIGN<"), std::string::npos);
    EXPECT_NE(g.find("<enable_read_access_control>true<"), std::string::npos);
  }
  EXPECT_NE(s.find("<data_protection_kind>NONE<"), std::string::npos);
  EXPECT_NE(e.find("<data_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(e.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
}

TEST(Security, PropertiesNameTheFolder) {
  EXPECT_THROW(securityProperties("/no/such/folder"), core::InputError);
}

}  // namespace
}  // namespace visform::dds
