// src/image/merge.h — combining renders of one film (different seeds and/or crop
// windows, e.g. from several machines) into one image.
//
// Each input sits at its glint:crop window of the glint:film (image_compare.h). Every output
// pixel is the sample-count weighted mean of the inputs covering it,
//   out = Σ spp_i · value_i / Σ spp_i,
// which is the mean of all the samples when every input pixel is a mean of spp_i
// independent samples. Inputs whose windows overlap must carry different seeds: the same
// seed gives the same sample streams, and merging them would only pretend to lower the noise.
#pragma once

#include <glint/io/image.h>
#include "image/compare.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace glint {

struct MergeInput {
  std::string name;  // for messages and glint:merged_from
  Image image;
  std::map<std::string, std::string> metadata;
};

struct MergeOptions {
  // Fill pixels no input covers with 0 (a warning) instead of failing.
  bool allow_holes = false;
  // Weigh every input 1 and accept inputs without glint:spp / glint:seed (EXRs not written
  // by glint). The seed check then only compares the seeds that are present.
  bool equal_weights = false;
  // Accept inputs marked glint:interrupted (stopped renders, checkpoints): their pixels
  // may hold fewer samples than glint:spp says of the others. Refused by default.
  bool allow_interrupted = false;
};

struct MergeResult {
  Image image;                                  // the union bounding box of the windows
  std::map<std::string, std::string> metadata;  // for write_exr
  PixelWindow window;                           // of the film
  int film_w = 0, film_h = 0;
  int64_t holes = 0;                            // uncovered pixels (only with allow_holes)
  int64_t min_spp = 0, max_spp = 0;             // per-pixel sample totals over covered pixels
  std::vector<std::string> warnings;
};

// Merges the inputs. Output metadata: glint:film, glint:crop (unless the whole film),
// glint:spp (the smallest per-pixel total over the covered pixels), glint:seed = "merged",
// glint:merged_seeds (every input seed, so merges of merges are still checked),
// glint:merged_from (input names, ", "-separated), glint:interrupted = "true" if any input
// was, glint:scene if all inputs agree, glint:holes when pixels were filled.
// Throws glint::Error naming the files for: no inputs, an interrupted input (unless
// allow_interrupted), channel count or film mismatch,
// missing/invalid glint:spp, overlapping inputs sharing a seed, uncovered pixels.
// Warns (MergeResult::warnings) when inputs differ in glint:scene, glint:defines or
// glint:integrator, and when holes were filled.
MergeResult merge_images(const std::vector<MergeInput>& inputs, const MergeOptions& options = {});

}  // namespace glint
