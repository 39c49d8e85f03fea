// Placeholder translation unit so that the analysis layer is a valid static
// library before its first real source lands; remove once analysis/ has sources.
namespace silo::analysis {
void analysis_layer_anchor() {}
}  // namespace silo::analysis
