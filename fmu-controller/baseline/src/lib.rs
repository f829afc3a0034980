// baseline controller cdylib
