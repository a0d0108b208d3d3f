// Owner of the one libtorch precompiled header (style.md §13).
