// Room for DDS Security's RTPS message protection in every message a secure
// participant sends (libs/dds/src/rtps_room.cpp: why and how).
#pragma once

namespace visform::dds {

// Turns the room on for this process (a secure participant calls it; plain
// processes never pay for it). False when it cannot be bound; true also when
// VISFORM_RTPS_ROOM=0 leaves it off on purpose.
bool enableRtpsRoom();

// True when libfastrtps's RTPSMessageGroup::insert_submessage calls come
// here (the interposer is bound) and enableRtpsRoom() was called.
bool rtpsRoomActive();

}  // namespace visform::dds
