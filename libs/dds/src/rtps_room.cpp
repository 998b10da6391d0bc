// Room for DDS Security's RTPS message protection, interposed on libfastrtps
// 2.9.1's RTPSMessageGroup::insert_submessage.
//
// Why: Debian 12's libfastrtps 2.9.1 (built with FASTDDS_STATISTICS and
// without NDEBUG) fills a message with submessages up to its buffer less the
// statistics submessage (44 bytes), and only then, in RTPSMessageGroup::send,
// wraps it in SRTPS_PREFIX/POSTFIX (rtps_protection_kind SIGN or ENCRYPT:
// 48 bytes and more), and appends the statistics submessage behind an
// assert that it still fits (RTPSStatisticsMessages.hpp:100). Fragments
// are sized with room for the protection, so one fragment alone fits; but a
// sample's short last fragment is packed behind the full one before it, and
// when the two end within the protection's size of the buffer's end the
// process aborts. Readout-window frames have every size, so a realtime world
// hit that at random (docs/security.md). Upstream fixed it in 2.13
// (eProsima/Fast-DDS #2485, "Fix memory problem when ciphering payload":
// append_message keeps calculate_extra_size_for_rtps_message() free).
//
// What this does is that fix from outside: before libfastrtps appends a
// submessage to a message that already holds some, it starts a new message
// when the protection would not fit behind the two. The executable defines
// the member function's symbol and libfastrtps.so calls it through its PLT,
// so the dynamic linker binds those calls here (as tid_cache.cpp does for
// syscall); this forwards to libfastrtps's own insert_submessage. It reads
// the group's fields through a copy of the class's member list (2.9.1's
// installed RTPSMessageGroup.h; sizeof is checked) and writes nothing of
// it: a flush and a new message header go through the library's own
// functions. Only for Fast DDS 2.9 (the layout is that version's); only
// after enableRtpsRoom() (a secure participant), so plain runs never pay.
#include "visform/dds/rtps_room.hpp"

#include <fastrtps/config.h>

#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR == 9 && HAVE_SECURITY
#define VISFORM_RTPS_ROOM 1
#endif

#ifdef VISFORM_RTPS_ROOM
#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fastdds/rtps/common/CDRMessage_t.h>
#include <fastdds/rtps/messages/RTPSMessageGroup.h>
#include <fastdds/rtps/messages/RTPSMessageSenderInterface.hpp>

namespace {

namespace rtps = eprosima::fastrtps::rtps;

#define VISFORM_INSERT_SUBMESSAGE "_ZN8eprosima8fastrtps4rtps16RTPSMessageGroup17insert_submessageERKNS1_12GuidPrefix_tEb"
constexpr const char* kAddInfoDst =
    "_ZN8eprosima8fastrtps4rtps16RTPSMessageGroup22add_info_dst_in_bufferEPNS1_12CDRMessage_tERKNS1_12GuidPrefix_tE";

// RTPSMessageGroup's data members in declaration order (2.9.1, HAVE_SECURITY).
struct GroupFields {
  rtps::RTPSMessageSenderInterface* sender;
  void* endpoint;
  rtps::CDRMessage_t* full_msg;
  rtps::CDRMessage_t* submessage_msg;
  rtps::GuidPrefix_t current_dst;
  void* participant;
  rtps::CDRMessage_t* encrypt_msg;
  std::chrono::steady_clock::time_point max_blocking_time_point;
  bool max_blocking_time_is_set;
  void* send_buffer;  // std::unique_ptr<RTPSMessageGroup_t>
  bool internal_buffer;
  std::uint32_t sent_bytes_limitation;
  std::uint32_t current_sent_bytes;
};
static_assert(sizeof(GroupFields) == sizeof(rtps::RTPSMessageGroup), "not Fast DDS 2.9's RTPSMessageGroup");

// What AESGCMGMAC_Transform::encode_rtps_message (2.9.1) adds to a message:
// SRTPS_PREFIX 4 and SecureDataHeader 20; when encrypting, SEC_BODY's header
// and length 8 and up to 31 bytes the cipher wants free; SRTPS_POSTFIX 4,
// common MAC 16, receiver MAC count 4 and 20 per receiver. Then the
// statistics submessage (RTPSStatisticsMessages.hpp: header 4 + data 40).
constexpr std::uint32_t kProtection = 4 + 20 + 8 + 31 + 4 + 16 + 4;
constexpr std::uint32_t kPerReceiver = 20;
constexpr std::uint32_t kStatistics = 44;
// RTPS header 20, INFO_SRC 24, INFO_DST 16: a new message cannot do better.
constexpr std::uint32_t kFreshMessage = 20 + 24 + 16;

using InsertFn = bool (*)(rtps::RTPSMessageGroup*, const rtps::GuidPrefix_t&, bool);
using AddInfoDstFn = bool (*)(rtps::RTPSMessageGroup*, rtps::CDRMessage_t*, const rtps::GuidPrefix_t&);

std::atomic<bool> enabled{false};

template <typename Fn>
Fn libraryFunction(const char* symbol) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, symbol));
}

}  // namespace

// Defines RTPSMessageGroup::insert_submessage(const GuidPrefix_t&, bool) for
// the dynamic linker (the asm label is its mangled name).
extern "C" bool visformInsertSubmessage(rtps::RTPSMessageGroup* self, const rtps::GuidPrefix_t& destination,
                                        bool is_big_submessage) __asm__(VISFORM_INSERT_SUBMESSAGE);

extern "C" bool visformInsertSubmessage(rtps::RTPSMessageGroup* self, const rtps::GuidPrefix_t& destination,
                                        bool is_big_submessage) {
  static const InsertFn insert = libraryFunction<InsertFn>(VISFORM_INSERT_SUBMESSAGE);
  static const AddInfoDstFn add_info_dst = libraryFunction<AddInfoDstFn>(kAddInfoDst);
  if (enabled.load(std::memory_order_relaxed) && add_info_dst != nullptr) {
    const auto& g = *reinterpret_cast<const GroupFields*>(self);
    const rtps::CDRMessage_t& full = *g.full_msg;
    if (g.sender != nullptr && full.length > kFreshMessage) {
      const auto receivers = static_cast<std::uint32_t>(g.sender->remote_participants().size());
      const std::uint64_t needed = std::uint64_t{full.length} + g.submessage_msg->length + kProtection +
                                   kPerReceiver * receivers + kStatistics;
      if (needed > full.max_size) {
        // As libfastrtps's own retry when a submessage does not fit: send
        // what the message holds, start a new one for this destination.
        self->flush_and_reset();
        add_info_dst(self, g.full_msg, destination);
      }
    }
  }
  return insert(self, destination, is_big_submessage);
}

namespace visform::dds {

bool rtpsRoomActive() {
  return enabled.load() &&
         dlsym(RTLD_DEFAULT, VISFORM_INSERT_SUBMESSAGE) == reinterpret_cast<void*>(&visformInsertSubmessage) &&
         libraryFunction<InsertFn>(VISFORM_INSERT_SUBMESSAGE) != nullptr &&
         libraryFunction<AddInfoDstFn>(kAddInfoDst) != nullptr;
}

bool enableRtpsRoom() {
  // VISFORM_RTPS_ROOM=0 leaves Fast DDS as it is (to show what the room prevents).
  const char* v = std::getenv("VISFORM_RTPS_ROOM");
  if (v != nullptr && std::strcmp(v, "0") == 0) return true;
  enabled.store(true);
  return rtpsRoomActive();
}

}  // namespace visform::dds

#else  // another Fast DDS: nothing to work around here

namespace visform::dds {
bool rtpsRoomActive() { return false; }
bool enableRtpsRoom() { return false; }
}  // namespace visform::dds

#endif
