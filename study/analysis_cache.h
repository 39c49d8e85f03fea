// The analysis of one amplitude, stored between units of work (docs/cluster.md):
// the unit "analysis A<A>" of a Work_job (study/work_job.h) analyses an amplitude
// (pipeline.h analyse_amplitude) and stores what it derived here, so that the
// processes drawing the figures and writing the report and summary read it back
// instead of analysing again, and so that a killed run resumes without redoing it.
//
// File: OUT/analysis/A<A>.bin, binary (the doubles as their bits, in
// the machine's byte order: every process of a job runs on the same kind of machine).
// It starts with the effective scene it was made for (run.threads aside); a file of
// another scene, of another format version, or of another byte order counts as
// missing. `silo run` removes the folder once summary.json and index.html are written:
// a rerun of a finished study analyses again, as it always did.
//
// Guarantees:
//  - read_analysis_cache() restores every derived field of Amplitude_results that
//    analyse_amplitude() sets, bit for bit (not `statistics`: analyse_chains computes
//    it from them); the files named are rebuilt under the study's own folder.
//  - Written atomically: a reader sees a whole file or none.
#pragma once
#include <cstddef>
#include <filesystem>

#include "study/pipeline.h"

namespace silo::study {

std::filesystem::path analysis_cache_file(const Study& study, std::size_t amplitude);

// Stores study.amplitudes[amplitude] (analysed) in its file.
void write_analysis_cache(const Study& study, std::size_t amplitude);

// Restores study.amplitudes[amplitude] (its deposit_files as plan_deposits or
// run_deposits set them) from its file; false if there is no valid file for this
// scene and these deposits. Throws silo::Error naming the file if it is truncated.
bool read_analysis_cache(Study& study, std::size_t amplitude);

// The bytes of that file, and their inverse on study.amplitudes[amplitude] (its
// deposit_files set; `source` names the bytes in errors): what silo.Study pickles.
std::string encode_analysis(const Study& study, std::size_t amplitude);
bool decode_analysis(Study& study, std::size_t amplitude, const std::string& bytes, const std::string& source);

// Removes OUT/analysis/ (after the study's final files are written).
void remove_analysis_caches(const Study& study);

}  // namespace silo::study
