"""rotormj.coupling"""
