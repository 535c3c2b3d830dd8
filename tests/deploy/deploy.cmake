# deployment lints
