// Placeholder: being written (env config presets and validation).
