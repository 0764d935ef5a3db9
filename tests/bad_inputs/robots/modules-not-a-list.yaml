name: t
modules: {a: 1}
