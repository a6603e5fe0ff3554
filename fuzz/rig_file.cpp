// libFuzzer target for the rig file reader (decode_rig). The input is taken twice: as a whole
// file (the header's checks), and as a payload behind a valid header with its checksum, so that
// the mutations reach the payload's reader instead of all stopping at the checksum. A refusal is
// an expected outcome and must come with a message; any exception, sanitizer report or failed
// invariant crashes and is reported. On success: the rig written again reads back, and written
// once more gives the same bytes (the reader keeps everything the writer needs).
#include <netsketch/io/rig_file.hpp>

#include <cstring>
#include <string>

#include "fuzz_check.hpp"

namespace {

netsketch::Status decode(const std::string& file, netsketch::BakedRig& out, std::string& message) {
  return netsketch::decode_rig(reinterpret_cast<const unsigned char*>(file.data()), file.size(), out, message);
}

void check_one(const std::string& file) {
  netsketch::BakedRig rig;
  std::string message;
  if (decode(file, rig, message) != netsketch::Status::ok) {
    NETSKETCH_FUZZ_CHECK(!message.empty());
    return;
  }
  NETSKETCH_FUZZ_CHECK(message.empty());
  NETSKETCH_FUZZ_CHECK(rig.database.size() > 0);
  NETSKETCH_FUZZ_CHECK(netsketch::validate_sketch(rig.sketch) == netsketch::Status::ok);
  const std::string again = netsketch::encode_rig(rig);
  netsketch::BakedRig back;
  NETSKETCH_FUZZ_CHECK(decode(again, back, message) == netsketch::Status::ok);
  NETSKETCH_FUZZ_CHECK(netsketch::encode_rig(back) == again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input = netsketch_fuzz::text(data, size);
  check_one(input);
  check_one(netsketch::detail::with_rig_header(input));
  return 0;
}
