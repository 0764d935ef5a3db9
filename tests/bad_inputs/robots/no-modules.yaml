name: t
modules: []
