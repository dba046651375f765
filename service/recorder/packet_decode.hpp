// An LCM packet of one of the recorder's channels to its message, or why it is not one.
//
// The packet is walked before the decoder lcm-gen 1.3.1 generated sees it, as that decoder
// trusts what it reads: a string length of 0 or less makes it throw (std::string::assign of
// length -1), and it allocates num_settings strings before it checks that they fit in the
// packet (2^31 of them for a mutated count). Well-formed here means: the type's fingerprint,
// every string's length within the packet, NUL-terminated and with no NUL inside, booleans 0
// or 1, a non-negative count whose elements fit in what is left, and no byte left over.
#pragma once

#include "service/recorder/inbound_message.hpp"

#include <cstddef>
#include <optional>
#include <string>

namespace geotraj::recorder {

// The message of the channel's type, or nullopt with `why` set to one sentence ("string
// 'source' has length 0 at byte 24").
std::optional<Message> decode_packet(Kind kind, const void *data, size_t size, std::string &why);

} // namespace geotraj::recorder
