// The ground tool's names for the recording format, which lib/tlm_record declares once (the
// SIL runner writes the same files).
#pragma once

#include "tlm_record.hpp"

namespace gnd {
using Record = tlm_record::Record;
using RecordWriter = tlm_record::Writer;
using RecordReader = tlm_record::Reader;
using tlm_record::unix_now_us;
}  // namespace gnd
