#pragma once
// Instance-mask files of the dataset-folder layout (docs/import.md, "Instance masks"):
// a single-channel 8/16-bit PNG of instance ids (0 = none) and the class of each id from,
// in this order: a sidecar "<same name>.csv" ("instance,class" or "id,class[,score]"), a
// folder-wide "classes.csv" beside the PNG (same format), or the id itself when it is
// >= 1000: class code id / 1000 (1 = trunk, 2 = pole, as LandmarkClass). Otherwise "instance".

#include <string>

#include "libspf/io/DatasetObservations.h"

namespace spf
{
/** Reads a mask PNG and its class table. Throws spf::Error naming the file (and line of the
 * table) for an unreadable PNG, a multi-channel or non-8/16-bit PNG, or a malformed table. */
InstanceMask readInstanceMaskFile(const std::string& pngPath);
}  // namespace spf
