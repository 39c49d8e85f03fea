// Placeholder translation unit so that the geometry layer is a valid static
// library before its first real source lands; remove once geometry/ has sources.
namespace silo::geometry {
void geometry_layer_anchor() {}
}  // namespace silo::geometry
