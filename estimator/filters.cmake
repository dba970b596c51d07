# (placeholder: filled by its area)
