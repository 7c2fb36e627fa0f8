# webview/ layer: see docs/architecture.md
