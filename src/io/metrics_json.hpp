#pragma once
// metrics.json's table (metrics_json.cpp): the fields' documentation, for schema.cpp's list of
// every output. Its values are computed beside the same rows.

#include "vipro/io/schema.hpp"

namespace vipro::io::detail {

OutputDoc metrics_doc();

}  // namespace vipro::io::detail
